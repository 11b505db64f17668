// Wall time of a whole 2-s digging stroke in one process (N = 200 control samples, 2000 plant
// subintervals). Targets and figures: docs/PERFORMANCE.md, measured by tools/bench.
//
//   - RunSimulation: tools::run_simulation exactly as excavator-sim calls it, minus reading the
//     configuration and writing files: it plans the stroke (inverse kinematics and expected soil
//     at every sample), builds controller and plant, runs the loop (with whatever that loop does
//     besides: the hold before the stroke, the bus codec's round trip of every frame) and records
//     every sample.
//   - CoreLoop: only the loop (DigTask + plant, sensors every subinterval, a command every
//     sample), on a plan built once outside the timing: what the firmware and the simulated
//     machine cost per stroke.
// The counter `realtime_factor` is the stroke's duration (2 s) over the wall time.
//
// This binary links the allocation counter through excavator_simulation (run_simulation counts
// the loop's allocations); its replaced malloc costs an atomic increment and the loop does not
// allocate, so the figures are unaffected, but that is why it is a program of its own.
#include <benchmark/benchmark.h>
#include <cstdint>
#include <memory>
#include <optional>

#include "firmware/config/config_file.hpp"
#include "firmware/control/dig_task.hpp"
#include "plant_sim/excavator_plant.hpp"
#include "tools/excavator_sim/simulation.hpp"

namespace excavator::bench {
namespace {

config::Scenario scenario_from_arg(std::int64_t bilayered) {
  return bilayered != 0 ? config::Scenario::bilayered : config::Scenario::homogeneous;
}

config::DigConfiguration default_configuration(std::int64_t reduced_model) {
  config::DigConfiguration c = config::load_dig_configuration(std::nullopt);
  c.controller.reduced_model = reduced_model != 0;
  return c;
}

benchmark::Counter realtime_factor(double simulated_s) {
  return benchmark::Counter(simulated_s, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_RunSimulation(benchmark::State& state) {
  const config::DigConfiguration cfg = default_configuration(state.range(1));
  const config::Scenario scenario = scenario_from_arg(state.range(0));
  for (auto _ : state) {
    tools::SimulationRun run = tools::run_simulation(cfg, scenario);
    benchmark::DoNotOptimize(run);
  }
  state.counters["realtime_factor"] = realtime_factor(cfg.trajectory.duration_s);
}
BENCHMARK(BM_RunSimulation)
    ->ArgNames({"bilayered", "reduced_model"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_CoreLoop(benchmark::State& state) {
  const config::DigConfiguration cfg = default_configuration(state.range(1));
  const config::Scenario scenario = scenario_from_arg(state.range(0));
  auto plan = std::make_unique<control::DesiredTrajectory>();
  const control::TrajectoryBuild build = control::build_desired_trajectory(
      cfg.nominal, cfg.trajectory, config::expected_soil(cfg, scenario), cfg.timing.sample_period_s, *plan);
  control::ControllerSettings settings;
  if (build.status != control::TrajectoryStatus::ok || !config::controller_settings(cfg.controller, settings)) {
    state.SkipWithError("the default configuration cannot be run");
    return;
  }
  const control::DiggingController controller(cfg.nominal, settings);
  const model::SoilProfile soil = config::plant_soil(cfg.soil, scenario);
  const int per_sample = cfg.timing.subintervals_per_sample();
  const std::uint64_t ticks = plan->samples() * static_cast<std::uint64_t>(per_sample);
  for (auto _ : state) {
    control::DigTask task(controller, *plan, per_sample, cfg.timing.subinterval_s);
    plant::ExcavatorPlant plant(cfg.plant, soil, cfg.timing.subinterval_s, plan->at(0).theta_rad);
    control::ControlOutput out;
    for (std::uint64_t tick = 0; tick < ticks; ++tick) {
      const hal::io::SensorReading sensed = plant.sensors();
      if (task.on_subinterval(tick, hal::io::SensorReading{sensed.theta_rad, sensed.bucket_force}, out)) {
        plant.set_command(out.command_N);
      }
      plant.step();
    }
    benchmark::DoNotOptimize(plant.state());
  }
  state.counters["realtime_factor"] = realtime_factor(cfg.trajectory.duration_s);
}
BENCHMARK(BM_CoreLoop)
    ->ArgNames({"bilayered", "reduced_model"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace excavator::bench

BENCHMARK_MAIN();
