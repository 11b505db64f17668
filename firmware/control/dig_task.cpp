#include "firmware/control/dig_task.hpp"

namespace excavator::control {

DigTask::DigTask(const DiggingController& controller, const DesiredTrajectory& plan, int subintervals_per_sample,
                 double subinterval_s)
    : controller_(controller),
      plan_(plan),
      subintervals_per_sample_(subintervals_per_sample),
      subinterval_s_(subinterval_s) {}

bool DigTask::on_subinterval(std::uint64_t tick, const SensorReading& reading, ControlOutput& out) {
  // A rate needs two readings one tick apart; the stroke starts at rest, so until then (and
  // after a gap in the readings) the rate is taken as zero rather than guessed.
  if (have_previous_ && tick == previous_tick_ + 1) {
    measurement_.theta_dot_rad_s = (reading.theta_rad - previous_theta_rad_) / subinterval_s_;
  } else {
    measurement_.theta_dot_rad_s.setZero();
  }
  have_previous_ = true;
  previous_tick_ = tick;
  previous_theta_rad_ = reading.theta_rad;
  measurement_.theta_rad = reading.theta_rad;
  measurement_.bucket_force = reading.bucket_force;

  const auto per_sample = static_cast<std::uint64_t>(subintervals_per_sample_);
  if (tick % per_sample != 0) return false;
  const std::uint64_t sample = tick / per_sample;
  out = controller_.step(plan_.at(static_cast<std::size_t>(sample)), measurement_);
  last_sample_ = static_cast<std::int64_t>(sample);
  return true;
}

}  // namespace excavator::control
