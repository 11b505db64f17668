#pragma once
/// The digging stroke as the firmware runs it: sensor readings arrive every subinterval
/// (0.001 s), the control law runs every sample (0.01 s = `subintervals_per_sample` ticks) and
/// its command is held until the next sample.
///
/// The same object drives the in-process simulation (excavator-sim) and the controller on the
/// bus, so both compute bit-identical commands from identical readings. Joint rates are the
/// backward difference of the last two encoder readings (one subinterval apart); the encoders
/// are the only position sensor, as on the machine.
///
/// on_subinterval(): O(1), no allocation, no OS call.
#include <cstdint>

#include "firmware/control/digging_controller.hpp"

namespace excavator::control {

/// One subinterval's sensor values as the HAL delivers them (already decoded and checked).
struct SensorReading {
  JointVector theta_rad = JointVector::Zero();
  model::SensorForce bucket_force;
};

class DigTask {
 public:
  /// Keeps references to `controller` and `plan`; both must outlive the task.
  DigTask(const DiggingController& controller, const DesiredTrajectory& plan, int subintervals_per_sample,
          double subinterval_s);

  /// Feeds the reading of subinterval `tick` (0, 1, 2, …, consecutive). On a sample tick
  /// (tick % subintervals_per_sample == 0) runs the control law, fills `out` and returns true.
  /// After the last plan sample the task keeps holding the plan's end pose.
  bool on_subinterval(std::uint64_t tick, const SensorReading& reading, ControlOutput& out);

  /// Index of the sample that the last command belongs to (−1 before the first).
  std::int64_t last_sample() const { return last_sample_; }
  /// True once every sample of the plan (k = 0..N−1) has been commanded.
  bool finished() const { return last_sample_ + 1 >= static_cast<std::int64_t>(plan_.samples()); }
  /// The measurement the last command was computed from.
  const JointMeasurement& last_measurement() const { return measurement_; }

 private:
  const DiggingController& controller_;
  const DesiredTrajectory& plan_;
  int subintervals_per_sample_;
  double subinterval_s_;
  bool have_previous_ = false;
  std::uint64_t previous_tick_ = 0;
  JointVector previous_theta_rad_ = JointVector::Zero();
  JointMeasurement measurement_;
  std::int64_t last_sample_ = -1;
};

}  // namespace excavator::control
