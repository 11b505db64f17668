// ns per plant subinterval: ExcavatorPlant::step, one classical RK4 step of Eq. (2) over the
// 0.001 s subinterval (four evaluations of D, C, G, β, Γ, Jᵀ·f and a 3×3 solve) plus the soil
// cut's advance and the next subinterval's soil reaction, Eq. (3).
//
// The plant's cost depends on its state, and stepping one plant for millions of iterations
// would carry it far from any real dig (end stops, out of the soil). So every iteration starts
// from a recorded state (recorded_dig.hpp) and runs what the real loop runs from it:
//   - AtSample: the `subintervals_per_sample` (10) steps that follow one sample's command;
//   - WholeDig: the whole 2-s stroke (2000 steps) open-loop, replaying the recorded commands,
//     which reproduces the recorded closed-loop states (the plant is deterministic).
// The counter `per_subinterval` divides the time by the steps taken; restoring the plant from
// its snapshot is inside the timing and is timed alone by BM_PlantRestore (< 2 % of it).
#include <benchmark/benchmark.h>
#include <cstddef>
#include <cstdint>

#include "plant_sim/excavator_plant.hpp"
#include "tests/benchmarks/recorded_dig.hpp"

namespace excavator::bench {
namespace {

config::Scenario scenario_from_arg(std::int64_t bilayered) {
  return bilayered != 0 ? config::Scenario::bilayered : config::Scenario::homogeneous;
}

// Seconds per subinterval, shown with SI prefixes next to the time per iteration.
benchmark::Counter per_subinterval(int subintervals_per_iteration) {
  return benchmark::Counter(static_cast<double>(subintervals_per_iteration),
                            benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_PlantAtSample(benchmark::State& state) {
  const RecordedDig& dig = recorded_dig(config::Scenario::homogeneous, model::CoriolisModel::full);
  const plant::ExcavatorPlant& snapshot = dig.plants.at(static_cast<std::size_t>(state.range(0)));
  const int steps = dig.subintervals_per_sample();
  plant::ExcavatorPlant plant = snapshot;
  for (auto _ : state) {
    plant = snapshot;
    for (int i = 0; i < steps; ++i) plant.step();
    benchmark::DoNotOptimize(plant.state());
  }
  state.counters["per_subinterval"] = per_subinterval(steps);
}
BENCHMARK(BM_PlantAtSample)->ArgName("sample")->Arg(0)->Arg(50)->Arg(100)->Arg(150);

void BM_PlantWholeDig(benchmark::State& state) {
  const RecordedDig& dig = recorded_dig(scenario_from_arg(state.range(0)), model::CoriolisModel::full);
  const int per_sample = dig.subintervals_per_sample();
  const std::size_t n = dig.commands_N.size();
  plant::ExcavatorPlant plant = dig.plants.front();
  for (auto _ : state) {
    plant = dig.plants.front();
    for (std::size_t k = 0; k < n; ++k) {
      plant.set_command(dig.commands_N[k]);
      for (int i = 0; i < per_sample; ++i) plant.step();
    }
    benchmark::DoNotOptimize(plant.state());
  }
  state.counters["per_subinterval"] = per_subinterval(static_cast<int>(n) * per_sample);
}
BENCHMARK(BM_PlantWholeDig)->ArgName("bilayered")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The snapshot copy both benchmarks above include (the plant carries a std::mt19937 for its
// force-sensor noise, 5 kB), to show that it does not distort them.
void BM_PlantRestore(benchmark::State& state) {
  const RecordedDig& dig = recorded_dig(config::Scenario::homogeneous, model::CoriolisModel::full);
  const plant::ExcavatorPlant& snapshot = dig.plants.at(100);
  plant::ExcavatorPlant plant = snapshot;
  for (auto _ : state) {
    plant = snapshot;
    benchmark::DoNotOptimize(plant);
  }
}
BENCHMARK(BM_PlantRestore);

}  // namespace
}  // namespace excavator::bench

BENCHMARK_MAIN();
