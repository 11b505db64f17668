// ns per control step: DiggingController::step, the primary computed-torque controller of
// Eq. (7) and the secondary PD position-force controller of Eq. (10) with their dynamics
// (D, C, G, β, Γ and its inverse at θd and at θ, the soil load through Jᵀ), Eq. (11)'s sum
// and the saturation — everything the firmware computes once per 0.01 s sample.
//
// Inputs are those of a real stroke (recorded_dig.hpp): the cost depends on whether the tip is
// in the soil and on the Coriolis switch, so each is timed separately, and once cycling through
// every sample of the stroke (the mean a real dig sees). The targets and the latest figures are
// in docs/PERFORMANCE.md; tools/bench measures them (also against another revision).
#include <benchmark/benchmark.h>
#include <cstddef>
#include <cstdint>

#include "firmware/control/digging_controller.hpp"
#include "tests/benchmarks/recorded_dig.hpp"

namespace excavator::bench {
namespace {

model::CoriolisModel coriolis_from_arg(std::int64_t reduced_model) {
  return reduced_model != 0 ? model::CoriolisModel::neglected : model::CoriolisModel::full;
}

// One sample of the stroke, the same inputs every iteration.
void BM_ControlStepAtSample(benchmark::State& state) {
  const RecordedDig& dig = recorded_dig(config::Scenario::homogeneous, coriolis_from_arg(state.range(0)));
  const auto k = static_cast<std::size_t>(state.range(1));
  const control::DiggingController controller(dig.config.nominal, dig.settings);
  const control::TrajectorySample& desired = dig.plan->at(k);
  const control::JointMeasurement& measured = dig.measurements.at(k);
  for (auto _ : state) {
    control::ControlOutput out = controller.step(desired, measured);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();  // the inputs are re-read each time, as in the loop
  }
}
BENCHMARK(BM_ControlStepAtSample)->ArgNames({"reduced_model", "sample"})->ArgsProduct({{0, 1}, {0, 50, 100, 150}});

// Every sample of the stroke in turn: the figure docs/PERFORMANCE.md compares with the target.
void BM_ControlStepWholeDig(benchmark::State& state) {
  const config::Scenario scenario = state.range(1) != 0 ? config::Scenario::bilayered : config::Scenario::homogeneous;
  const RecordedDig& dig = recorded_dig(scenario, coriolis_from_arg(state.range(0)));
  const control::DiggingController controller(dig.config.nominal, dig.settings);
  const std::size_t n = dig.measurements.size();
  std::size_t k = 0;
  for (auto _ : state) {
    control::ControlOutput out = controller.step(dig.plan->at(k), dig.measurements[k]);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
    k = k + 1 == n ? 0 : k + 1;
  }
}
BENCHMARK(BM_ControlStepWholeDig)->ArgNames({"reduced_model", "bilayered"})->ArgsProduct({{0, 1}, {0, 1}});

}  // namespace
}  // namespace excavator::bench

BENCHMARK_MAIN();
