#include "plant_sim/plant_node_settings.hpp"

#include <cmath>
#include <cstdint>

namespace excavator::plant {

PlantNodeSettings plant_node_settings(const config::DigConfiguration& cfg, PlantMode mode, std::size_t plan_samples) {
  const double subinterval_s = cfg.timing.subinterval_s;
  PlantNodeSettings settings;
  settings.mode = mode;
  settings.subinterval_ns = static_cast<std::int64_t>(std::llround(subinterval_s * 1e9));
  settings.command_timeout_subintervals = cfg.runtime.command_timeout_subintervals;
  settings.lockstep_command_timeout_ns =
      static_cast<std::int64_t>(std::llround(cfg.runtime.lockstep_command_timeout_s * 1e9));
  settings.status_period_subintervals = static_cast<int>(std::llround(cfg.runtime.status_period_s / subinterval_s));
  settings.exit_after_lock_ns = static_cast<std::int64_t>(std::llround(3.0 * cfg.runtime.status_period_s * 1e9));
  const std::uint64_t stroke_steps = (plan_samples + static_cast<std::size_t>(cfg.timing.hold_before_dig_samples +
                                                                              cfg.timing.hold_after_dig_samples)) *
                                     static_cast<std::size_t>(cfg.timing.subintervals_per_sample());
  // Real time also runs while the controller starts up: allow for its whole wait.
  settings.max_steps =
      2 * stroke_steps + static_cast<std::uint64_t>(std::llround(cfg.runtime.plant_wait_timeout_s / subinterval_s));
  return settings;
}

}  // namespace excavator::plant
