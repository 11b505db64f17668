#pragma once
/// The taught plan from a teach run's bus log alone (excavator-teach, docs/TEACH_AND_REPEAT.md):
/// the joint path the encoders measured and the bucket forces the force sensor measured, turned
/// into the controller's plan, θd, θ̇d and θ̈d every control period and the expected force along
/// the path.
///
/// - The frames come from the project's one candump reader (through excavator-trace's
///   TraceReader) and the codec generated from hal/excavator.dbc: EncoderBoomArm and
///   EncoderBucket give θ2, θ3, θ4 (one set per 1-ms subinterval), BucketForce (F_t, F_n) in the
///   sensor's frame, ControllerStatus the teach's states. A frame the codec refuses (wrong
///   length, a value out of its DBC range) or whose CRC fails is not used, and counted.
/// - The dig is the span from the first ControllerStatus `dig` to the first `finished` (the
///   operator's dig and the hold of its end pose): plan sample k is at t_dig + k·T.
/// - Smoothing: the 1-ms encoder readings are quantised (10 µrad in the DBC) and differentiating
///   them at 1 ms would amplify that into rate noise of ±10 mrad/s and acceleration noise of
///   ±10 rad/s². At each plan sample a quadratic θ(t) ≈ a + b·(t − tk) + c·(t − tk)² is fitted by
///   least squares to every reading within ±h (`half_window_s`, 20 ms by default: about 40
///   readings), and θd = a, θ̇d = b, θ̈d = 2c. On a smooth path its bias is at most
///   |θ'''|·h²/10 on θ̇d and |θ''''|·h²/14 on θ̈d (the first neglected terms of the
///   fit's moments), and the quantisation's share at most 3q/(4h) on θ̇d. The window takes
///   readings from before and after the dig too (the hold and the hand-over are in the log),
///   so it stays centred at both ends.
/// - The expected force F^d at tk: the mean of the sensor readings within ±T/2, each turned into
///   the base frame with the bucket angle θ234 the encoders gave at that time
///   (force_sensor_frame.hpp). The soil volume and payload the controller's model carries are
///   Eq. (3)'s cut model along the taught tip path in the expected soil, as for a planned
///   stroke (the bus carries no payload measurement).
///
/// Start-up code: allocates, throws.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/taught_trajectory.hpp"
#include "tools/excavator_trace/trace_reader.hpp"

namespace excavator::teleop {

/// A teach log the plan cannot be made from: what() says why (and where, for a bad line).
class TeachLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EncoderSample {
  double time_s = 0.0;
  model::JointVector theta_rad = model::JointVector::Zero();
  std::int64_t stamp_ns = 0;  ///< the log's time stamp, ns since the epoch
};

struct ForceSample {
  double time_s = 0.0;
  model::PlaneVector force_on_tip_N = model::PlaneVector::Zero();  ///< base frame
  std::int64_t stamp_ns = 0;
};

/// What the log held. Times are seconds from `origin_ns`: the first `dig` status (so the plan's
/// times, and the bits of its fits, do not depend on where the recording began), or the log's
/// first frame when there is none.
struct TeachRecording {
  std::int64_t origin_ns = 0;  ///< ns since the epoch
  std::vector<EncoderSample> encoders;
  std::vector<ForceSample> forces;
  double dig_start_s = -1.0;  ///< first ControllerStatus dig (−1: none)
  double dig_end_s = -1.0;    ///< first ControllerStatus finished after it (−1: none)
  std::size_t frames = 0;
  std::size_t unusable_frames = 0;  ///< sensor or status frames the codec or the CRC refused
};

/// Reads every frame of `reader`. Throws trace::TraceInputError for a malformed line.
/// `nominal` turns the sensor's force into the base frame.
[[nodiscard]] TeachRecording read_teach_recording(trace::TraceReader& reader,
                                                  const model::ExcavatorParameters& nominal);

struct TeachSettings {
  double sample_period_s = 0.01;
  double half_window_s = 0.02;  ///< h of the quadratic fit, ≥ 2 readings' spacing
};

/// The plan samples k = 0..N of `recording`'s dig. Throws TeachLogError when the log has no dig
/// (no `dig` or `finished` status), fewer than 3 encoder readings in a fit window, or a dig
/// longer than the firmware's plan table.
[[nodiscard]] std::vector<control::TaughtSample> taught_samples(const TeachRecording& recording,
                                                                const config::DigConfiguration& config,
                                                                config::Scenario scenario,
                                                                const TeachSettings& settings);

/// One smoothing fit: θ, θ̇, θ̈ at `t_s` from the readings within ±half_window_s. Returns false
/// when fewer than 3 readings fall in the window (or they do not determine a quadratic).
[[nodiscard]] bool fit_quadratic(std::span<const EncoderSample> encoders, double t_s, double half_window_s,
                                 model::JointVector& theta_rad, model::JointVector& theta_dot_rad_s,
                                 model::JointVector& theta_ddot_rad_s2);

/// Writes the plan file (stroke_plan.hpp's kTaughtPlanHeader, 17 significant digits). Throws
/// std::runtime_error naming the file when it cannot be written.
void write_taught_plan(const std::filesystem::path& file, const std::vector<control::TaughtSample>& samples);

}  // namespace excavator::teleop
