#include "tests/benchmarks/recorded_dig.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <utility>

#include "firmware/config/config_file.hpp"
#include "firmware/control/dig_task.hpp"

namespace excavator::bench {
namespace {

[[noreturn]] void give_up(const char* what) {
  std::fprintf(stderr, "benchmark setup: %s with config/default.toml; nothing can be timed\n", what);
  std::abort();
}

// The same loop as tools/excavator_sim/simulation.cpp (sensors every subinterval, a command
// every sample), minus the logging, plus the snapshots.
std::unique_ptr<RecordedDig> record(config::Scenario scenario, model::CoriolisModel coriolis) {
  auto dig = std::make_unique<RecordedDig>();
  dig->scenario = scenario;
  dig->config = config::load_dig_configuration(std::nullopt);
  dig->config.controller.reduced_model = coriolis == model::CoriolisModel::neglected;
  if (!config::controller_settings(dig->config.controller, dig->settings)) give_up("invalid controller gains");
  dig->plan = std::make_unique<control::DesiredTrajectory>();
  const control::TrajectoryBuild build = control::build_desired_trajectory(
      dig->config.nominal, dig->config.trajectory, config::expected_soil(dig->config, scenario),
      dig->config.timing.sample_period_s, *dig->plan);
  if (build.status != control::TrajectoryStatus::ok) give_up("the desired trajectory cannot be built");

  // The controller keeps a reference to dig->config.nominal, which lives as long as `dig`.
  const control::DiggingController controller(dig->config.nominal, dig->settings);
  const int per_sample = dig->subintervals_per_sample();
  control::DigTask task(controller, *dig->plan, per_sample, dig->config.timing.subinterval_s);
  plant::ExcavatorPlant plant(dig->config.plant, config::plant_soil(dig->config.soil, scenario),
                              dig->config.timing.subinterval_s, dig->plan->at(0).theta_rad);
  const std::size_t n = dig->plan->samples();
  dig->measurements.reserve(n);
  dig->commands_N.reserve(n);
  dig->plants.reserve(n);
  control::ControlOutput out;
  const std::uint64_t ticks = static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(per_sample);
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    const hal::io::SensorReading sensed = plant.sensors();
    if (task.on_subinterval(tick, hal::io::SensorReading{sensed.theta_rad, sensed.bucket_force}, out)) {
      if (out.status != control::ControlStatus::ok) give_up("the controller faulted during the recorded dig");
      plant.set_command(out.command_N);
      dig->measurements.push_back(task.last_measurement());
      dig->commands_N.push_back(out.command_N);
      dig->plants.push_back(plant);
    }
    plant.step();
  }
  return dig;
}

}  // namespace

const RecordedDig& recorded_dig(config::Scenario scenario, model::CoriolisModel coriolis) {
  // Benchmarks register and run on one thread, so a plain map is enough.
  static std::map<std::pair<config::Scenario, model::CoriolisModel>, std::unique_ptr<RecordedDig>> cache;
  std::unique_ptr<RecordedDig>& slot = cache[{scenario, coriolis}];
  if (!slot) slot = record(scenario, coriolis);
  return *slot;
}

}  // namespace excavator::bench
