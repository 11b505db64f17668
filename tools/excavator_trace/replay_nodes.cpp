#include "tools/excavator_trace/replay_nodes.hpp"

#include <cmath>
#include <csignal>
#include <memory>
#include <vector>

#include "firmware/app/control_loop.hpp"
#include "firmware/app/dig_controller_app.hpp"
#include "firmware/config/config_file.hpp"
#include "firmware/program/bus_setup.hpp"
#include "firmware/program/controller_assembly.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "hal/link/controller_link.hpp"
#include "hal/link/plant_link.hpp"
#include "hal/link/protocol_ids.hpp"
#include "plant_sim/excavator_plant.hpp"
#include "plant_sim/plant_node.hpp"
#include "plant_sim/plant_node_settings.hpp"

namespace excavator::trace {

hal::can::IdFilter node_filter(ReplayNode node) {
  return program::listening_filter(node == ReplayNode::controller
                                       ? std::span<const hal::link::IdBlock>(hal::link::kControllerListensTo)
                                       : std::span<const hal::link::IdBlock>(hal::link::kPlantListensTo));
}

// As firmware/linux/excavator_controller.cpp builds and runs it, without the OS around it.
std::string run_controller(const config::DigConfiguration& cfg, config::Scenario scenario, TraceMode mode,
                           hal::can::CanBus& bus, ReplayClock& clock) {
  program::ControllerAssembly firmware(cfg, scenario);
  app::DigControllerApp& dig = firmware.app();
  hal::link::ControllerLink link(bus, clock);
  app::LoopStatistics stats;
  const app::LoopSettings loop =
      firmware.loop_settings(mode == TraceMode::lockstep ? app::LoopMode::lockstep : app::LoopMode::realtime);
  dig.start();
  const std::uint64_t ticks = app::run_control_loop(loop, clock, link, dig, stats);
  return std::to_string(ticks) + " ticks, state " + std::string(hal::io::to_string(dig.state())) + ", fault " +
         std::string(hal::io::to_string(dig.fault())) + ", rejected frames " +
         std::to_string(link.rejections().total());
}

// As plant_sim/excavator_plant_main.cpp builds and runs it (plant_node_settings), without the
// OS around it.
std::string run_plant(const config::DigConfiguration& cfg, config::Scenario scenario, TraceMode mode,
                      hal::can::CanBus& bus, ReplayClock& clock) {
  const std::unique_ptr<control::DesiredTrajectory> plan = program::plan_stroke(cfg, scenario);
  plant::ExcavatorPlant machine(cfg.plant, config::plant_soil(cfg.soil, scenario), cfg.timing.subinterval_s,
                                plan->at(0).theta_rad);
  const plant::PlantNodeSettings settings = plant::plant_node_settings(
      cfg, mode == TraceMode::lockstep ? plant::PlantMode::lockstep : plant::PlantMode::realtime, plan->samples());
  std::vector<plant::PlantStepRecord> log_storage(static_cast<std::size_t>(settings.max_steps + 2));
  plant::PlantLog log(log_storage);

  hal::link::PlantLink link(bus, clock);
  ReplayTicker ticker(clock);
  plant::PlantNode node(machine, link, log, clock, ticker, settings);
  static const volatile std::sig_atomic_t kNeverStop = 0;
  const plant::PlantRunReport report = node.run(&kNeverStop);
  return std::to_string(machine.steps()) + " subintervals, ended " + plant::to_string(report.exit) +
         ", valves closed at subinterval " + std::to_string(report.lock_step) + ", rejected frames " +
         std::to_string(link.rejections().total());
}

}  // namespace excavator::trace
