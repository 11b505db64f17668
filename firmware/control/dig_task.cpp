#include "firmware/control/dig_task.hpp"

#include <algorithm>

namespace excavator::control {

DigTask::DigTask(const DiggingController& controller, const DesiredTrajectory& plan, int subintervals_per_sample,
                 double subinterval_s, int hold_samples)
    : controller_(controller),
      plan_(plan),
      subintervals_per_sample_(subintervals_per_sample),
      subinterval_s_(subinterval_s),
      hold_samples_(hold_samples > 0 ? hold_samples : 0),
      rest_at_start_(plan.at(0)),
      robust_(controller.settings().law == ControlLaw::robust),
      robust_law_(controller, subintervals_per_sample, subinterval_s) {
  // Holding means standing still at the start pose: no rate, no acceleration, no cut yet.
  rest_at_start_.theta_dot_rad_s.setZero();
  rest_at_start_.theta_ddot_rad_s2.setZero();
}

bool DigTask::on_subinterval(std::uint64_t tick, const SensorReading& reading, ControlOutput& out) {
  const std::int64_t source = reading.source_tick >= 0 ? reading.source_tick : static_cast<std::int64_t>(tick);
  // The rate needs two distinct readings; the stroke starts at rest, so before the second
  // one the rate is zero rather than guessed. A repeated reading (no new frame) keeps it.
  if (robust_) {
    if (!have_previous_ || source > previous_source_tick_) {
      const auto per = static_cast<std::uint64_t>(subintervals_per_sample_);
      // Bounded work per reading: a gap longer than a sample is predicted as one sample (the
      // app's sensor watchdog faults after a few missing subintervals anyway).
      const int since =
          have_previous_
              ? static_cast<int>(std::min<std::int64_t>(source - previous_source_tick_, subintervals_per_sample_))
              : 0;
      // The subinterval that ended with this reading, counted within its sample (on the task's
      // ticks: the plant's source ticks may count from another origin).
      const int within = tick == 0 ? 0 : static_cast<int>((tick - 1) % per);
      robust_law_.on_reading(reading, since, within, measurement_);
      have_previous_ = true;
      previous_source_tick_ = source;
    }
  } else if (!have_previous_) {
    measurement_.theta_dot_rad_s.setZero();
  } else if (source > previous_source_tick_) {
    const double elapsed_s = static_cast<double>(source - previous_source_tick_) * subinterval_s_;
    measurement_.theta_dot_rad_s = (reading.theta_rad - previous_theta_rad_) / elapsed_s;
  }
  if (!robust_ && (!have_previous_ || source > previous_source_tick_)) {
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
  const TrajectorySample& desired = plan_sample < 0 ? rest_at_start_ : plan_.at(static_cast<std::size_t>(plan_sample));
  out = robust_ ? robust_law_.step(plan_, plan_sample, rest_at_start_, measurement_)
                : controller_.step(desired, measurement_);
  last_sample_ = sample;
  last_desired_theta_rad_ = desired.theta_rad;
  return true;
}

}  // namespace excavator::control
