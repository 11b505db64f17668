// After initialisation a whole dig allocates nothing (docs/RUNTIME.md): this binary links the
// allocation counter, which replaces the global operator new family and malloc/calloc/realloc,
// and compares the process-wide count before and after the loop.
#include <cstdint>
#include <cstdlib>
#include <gtest/gtest.h>
#include <new>

#include "hal/os/allocation_counter.hpp"
#include "tests/scenarios/dig_loop.hpp"
#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {
namespace {

// A store through a volatile pointer keeps the compiler from eliding the allocation.
void* volatile g_allocation_sink = nullptr;

TEST(HeapAllocationCounter, CountsOperatorNewAndMalloc) {
  ASSERT_TRUE(hal::os::heap_allocations_counted()) << "the counter is not linked into this binary";
  const std::uint64_t before = hal::os::heap_allocations();
  g_allocation_sink = ::operator new(64);
  ::operator delete(g_allocation_sink);
  const std::uint64_t after_new = hal::os::heap_allocations();
  g_allocation_sink = std::malloc(64);
  std::free(g_allocation_sink);
  const std::uint64_t after_malloc = hal::os::heap_allocations();
  EXPECT_EQ(after_new - before, 1U) << "operator new must count once";
  EXPECT_EQ(after_malloc - after_new, 1U) << "malloc must count once";
}

class ZeroHeapAllocations : public ::testing::TestWithParam<DigCase> {};

TEST_P(ZeroHeapAllocations, FullDigAllocatesNothingAfterInitialisation) {
  DigLoop loop(configuration_for(GetParam().controller_model), GetParam().scenario);  // may allocate
  const std::uint64_t before = hal::os::heap_allocations();
  const DigLoopOutcome outcome = loop.run();
  const std::uint64_t after = hal::os::heap_allocations();
  EXPECT_EQ(after - before, 0U) << "heap allocations during the loop of " << outcome.samples_commanded << " samples";
  // The loop must really have dug: every sample commanded, no fault, soil cut where there is soil.
  EXPECT_EQ(outcome.plan_samples_commanded, 200U);
  EXPECT_EQ(outcome.samples_commanded,
            200U + static_cast<std::uint64_t>(default_configuration().timing.hold_before_dig_samples))
      << "the start-pose hold runs before the plan";
  EXPECT_EQ(outcome.fault_samples, 0U);
  if (GetParam().scenario != config::Scenario::free) {
    EXPECT_GT(outcome.soil_volume_m3, 0.0);
  }
  EXPECT_GT(outcome.last_command_N.cwiseAbs().maxCoeff(), 0.0);
}

TEST_P(ZeroHeapAllocations, SimulationSummaryReportsNoAllocationsInItsLoop) {
  // run_simulation measures the same thing around its own loop (heap_allocations_in_loop in
  // summary.json); with the counter linked that figure is a measurement, not a default zero.
  ASSERT_TRUE(hal::os::heap_allocations_counted());
  const tools::SimulationRun run = run_default_dig(GetParam());
  EXPECT_EQ(run.summary.heap_allocations_in_loop, 0U);
  EXPECT_EQ(run.rows.size(), 200U);
}

INSTANTIATE_TEST_SUITE_P(DefaultExcavator, ZeroHeapAllocations, ::testing::ValuesIn(every_case()), DigCaseName());

}  // namespace
}  // namespace excavator::scenario_tests
