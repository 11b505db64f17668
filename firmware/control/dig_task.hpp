#pragma once
/// The digging stroke as the firmware runs it: sensor readings arrive every subinterval
/// (0.001 s), the control law runs every sample (0.01 s = `subintervals_per_sample` ticks) and
/// its command is held until the next sample. The stroke may begin with `hold_samples`
/// samples that hold the plan's start pose at rest (the controller's hold state), so that
/// the machine is settled under control before it moves; the plan's sample k is then
/// commanded at task sample hold_samples + k.
///
/// The same object drives the in-process simulation (excavator-sim) and the controller on the
/// bus, so both compute bit-identical commands from identical readings. Joint rates are the
/// backward difference of the last two distinct encoder readings, divided by the plant
/// subintervals between them (`SensorReading::source_tick`); the encoders are the only
/// position sensor, as on the machine. On the bus a reading can arrive late or twice: a
/// repeated reading keeps the last rate instead of reporting a false stop.
///
/// With ControllerSettings::law = robust the rates (and the position used) come instead from
/// the robust law's observer, fed with every distinct reading, and the command from
/// RobustDigLaw::step (robust_dig_law.hpp); the measurement then holds its estimates.
///
/// on_subinterval(): O(1), no allocation, no OS call.
#include <cstdint>

#include "firmware/control/digging_controller.hpp"
#include "firmware/control/robust_dig_law.hpp"
#include "hal/io/sensor_reading.hpp"

namespace excavator::control {

using hal::io::SensorReading;

class DigTask {
 public:
  /// Keeps references to `controller` and `plan`; both must outlive the task.
  DigTask(const DiggingController& controller, const DesiredTrajectory& plan, int subintervals_per_sample,
          double subinterval_s, int hold_samples = 0);

  /// Feeds the reading of subinterval `tick` (0, 1, 2, …, consecutive). On a sample tick
  /// (tick % subintervals_per_sample == 0) runs the control law, fills `out` and returns true.
  /// After the last plan sample the task keeps holding the plan's end pose.
  [[nodiscard]] bool on_subinterval(std::uint64_t tick, const SensorReading& reading, ControlOutput& out);

  /// Index of the task sample that the last command belongs to (−1 before the first).
  [[nodiscard]] std::int64_t last_sample() const { return last_sample_; }
  /// The plan sample the last command tracked: −1 before the first and during the hold.
  [[nodiscard]] std::int64_t last_plan_sample() const { return last_sample_ - hold_samples_; }
  /// True while the start pose is held (no command yet counts as holding).
  [[nodiscard]] bool holding() const { return last_sample_ < hold_samples_; }
  /// True once every sample of the plan (k = 0..N−1) has been commanded.
  [[nodiscard]] bool finished() const { return last_plan_sample() + 1 >= static_cast<std::int64_t>(plan_.samples()); }
  [[nodiscard]] int hold_samples() const { return hold_samples_; }
  /// The joint angles the last command tracked (the plan's, or the start pose during the hold).
  [[nodiscard]] const JointVector& last_desired_theta_rad() const { return last_desired_theta_rad_; }
  /// The measurement the last command was computed from.
  [[nodiscard]] const JointMeasurement& last_measurement() const { return measurement_; }

 private:
  const DiggingController& controller_;
  const DesiredTrajectory& plan_;
  int subintervals_per_sample_;
  double subinterval_s_;
  int hold_samples_;
  TrajectorySample rest_at_start_;
  bool have_previous_ = false;
  std::int64_t previous_source_tick_ = 0;
  JointVector previous_theta_rad_ = JointVector::Zero();
  JointMeasurement measurement_;
  std::int64_t last_sample_ = -1;
  JointVector last_desired_theta_rad_ = JointVector::Zero();
  bool robust_ = false;
  RobustDigLaw robust_law_;
};

}  // namespace excavator::control
