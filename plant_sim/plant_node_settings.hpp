#pragma once
/// The plant node's settings as excavator-plant derives them from the configuration: one place
/// for the program and for a replay of a trace into the plant (excavator-trace replay), so that
/// both run the same node. Start-up code.
#include <cstddef>

#include "firmware/config/dig_configuration.hpp"
#include "plant_sim/plant_node.hpp"

namespace excavator::plant {

/// Timeouts, status period and exit delay from `cfg.runtime` in `cfg.timing`'s subintervals,
/// and the safety net max_steps: twice the stroke of `plan_samples` samples with its holds,
/// plus the controller's whole start-up wait (a real-time plant also runs while the controller
/// starts). Cannot fail for a configuration the loader accepted.
[[nodiscard]] PlantNodeSettings plant_node_settings(const config::DigConfiguration& cfg, PlantMode mode,
                                                    std::size_t plan_samples);

}  // namespace excavator::plant
