#include "firmware/control/dig_task.hpp"

namespace excavator::control {

DigTask::DigTask(const DiggingController& controller, const DesiredTrajectory& plan, int subintervals_per_sample,
                 double subinterval_s, int hold_samples)
    : controller_(controller),
      plan_(plan),
      subintervals_per_sample_(subintervals_per_sample),
      subinterval_s_(subinterval_s),
      hold_samples_(hold_samples > 0 ? hold_samples : 0),
      rest_at_start_(plan.at(0)) {
  // Holding means standing still at the start pose: no rate, no acceleration, no cut yet.
  rest_at_start_.theta_dot_rad_s.setZero();
  rest_at_start_.theta_ddot_rad_s2.setZero();
}

bool DigTask::on_subinterval(std::uint64_t tick, const SensorReading& reading, ControlOutput& out) {
  const std::int64_t source = reading.source_tick >= 0 ? reading.source_tick : static_cast<std::int64_t>(tick);
  // The rate needs two distinct readings; the stroke starts at rest, so before the second
  // one the rate is zero rather than guessed. A repeated reading (no new frame) keeps it.
  if (!have_previous_) {
    measurement_.theta_dot_rad_s.setZero();
  } else if (source > previous_source_tick_) {
    const double elapsed_s = static_cast<double>(source - previous_source_tick_) * subinterval_s_;
    measurement_.theta_dot_rad_s = (reading.theta_rad - previous_theta_rad_) / elapsed_s;
  }
  if (!have_previous_ || source > previous_source_tick_) {
    have_previous_ = true;
    previous_source_tick_ = source;
    previous_theta_rad_ = reading.theta_rad;
    measurement_.theta_rad = reading.theta_rad;
    measurement_.bucket_force = reading.bucket_force;
  }

  const auto per_sample = static_cast<std::uint64_t>(subintervals_per_sample_);
  if (tick % per_sample != 0) return false;
  const auto sample = static_cast<std::int64_t>(tick / per_sample);
  const std::int64_t plan_sample = sample - hold_samples_;
  out = controller_.step(plan_sample < 0 ? rest_at_start_ : plan_.at(static_cast<std::size_t>(plan_sample)),
                         measurement_);
  last_sample_ = sample;
  return true;
}

}  // namespace excavator::control
