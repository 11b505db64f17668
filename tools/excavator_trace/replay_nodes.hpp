#pragma once
/// The two nodes as excavator-controller and excavator-plant build them, run on a replay's bus
/// and clock instead of SocketCAN and the monotonic clock: the firmware's loop
/// (app::run_control_loop, DigControllerApp) behind ControllerLink, or the plant's PlantNode
/// and ExcavatorPlant behind PlantLink. The same objects with the same settings as the
/// programs' main()s, so that a change of either node's behaviour shows in a replay.
#include <string>

#include "firmware/config/dig_configuration.hpp"
#include "hal/can/scripted_bus.hpp"
#include "tools/excavator_trace/replay_clock.hpp"
#include "tools/excavator_trace/replay_script.hpp"

namespace excavator::trace {

/// The node's receive filter, as the program opens its bus with it (program::open_bus).
[[nodiscard]] hal::can::IdFilter node_filter(ReplayNode node);

/// Runs excavator-controller's dig of `scenario` in `mode` on `bus` and `clock` to its end.
/// Returns a one-line account ("412 ticks, state done, fault none, rejected frames 0").
/// Throws config::ConfigError / program::SetupError for a configuration the program refuses.
[[nodiscard]] std::string run_controller(const config::DigConfiguration& cfg, config::Scenario scenario, TraceMode mode,
                                         hal::can::CanBus& bus, ReplayClock& clock);

/// Runs excavator-plant likewise. Returns "2191 subintervals, ended dig_complete, …".
[[nodiscard]] std::string run_plant(const config::DigConfiguration& cfg, config::Scenario scenario, TraceMode mode,
                                    hal::can::CanBus& bus, ReplayClock& clock);

}  // namespace excavator::trace
