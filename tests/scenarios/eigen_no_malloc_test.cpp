// A whole dig with Eigen's heap forbidden (EIGEN_RUNTIME_NO_MALLOC): Eigen asserts on any
// allocation it makes while Eigen::internal::set_is_malloc_allowed(false) is in force. The
// firmware and plant sources are compiled into this binary with the same definition and with
// assertions on (tests/scenarios/CMakeLists.txt), so their Eigen expressions are checked too.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif
#ifdef NDEBUG
#error "this test needs assertions: Eigen reports a forbidden allocation through eigen_assert"
#endif

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "tests/scenarios/default_dig.hpp"
#include "tests/scenarios/dig_loop.hpp"

namespace excavator::scenario_tests {
namespace {

/// Forbids Eigen's heap for its lifetime.
class EigenHeapForbidden {
 public:
  EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(false); }
  ~EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(true); }
  EigenHeapForbidden(const EigenHeapForbidden&) = delete;
  EigenHeapForbidden& operator=(const EigenHeapForbidden&) = delete;
};

// Volatile so the compiler cannot see the size (or drop the vector).
volatile Eigen::Index g_dynamic_size = 5;
volatile double g_sink = 0.0;

TEST(EigenNoMallocGuard, ADynamicEigenAllocationAbortsWhileForbidden) {
  // Proves the guard is armed in this build: without it the dig below would prove nothing.
  EXPECT_DEATH(
      {
        const EigenHeapForbidden forbidden;
        const Eigen::VectorXd v = Eigen::VectorXd::Ones(g_dynamic_size);
        g_sink = v.sum();
      },
      "heap allocation is forbidden");
}

class EigenNoMalloc : public ::testing::TestWithParam<DigCase> {};

TEST_P(EigenNoMalloc, FullDigRunsWithEigensHeapForbidden) {
  DigLoop loop(configuration_for(GetParam().controller_model), GetParam().scenario);
  DigLoopOutcome outcome;
  {
    const EigenHeapForbidden forbidden;  // an Eigen allocation in the loop aborts the binary here
    outcome = loop.run();
  }
  EXPECT_EQ(outcome.plan_samples_commanded, 200U);
  EXPECT_EQ(outcome.samples_commanded,
            200U + static_cast<std::uint64_t>(default_configuration().timing.hold_before_dig_samples))
      << "the start-pose hold runs before the plan";
  EXPECT_EQ(outcome.fault_samples, 0U);
  if (GetParam().scenario != config::Scenario::free) {
    EXPECT_GT(outcome.soil_volume_m3, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(DefaultExcavator, EigenNoMalloc, ::testing::ValuesIn(every_case()), DigCaseName());

TEST(EigenNoMalloc, RobustLawDigOnALaggingNoisyMachineRunsWithEigensHeapForbidden) {
  // The second control law (its observer, lag inverse and sampled-data gains) in the loop.
  config::DigConfiguration cfg = default_configuration();
  cfg.controller.law = control::ControlLaw::robust;
  cfg.plant.actuator = config::ActuatorKind::first_order;
  cfg.plant.actuator_time_constant_s = 0.010;
  cfg.plant.encoder_resolution_rev = 1.52587890625e-05;
  cfg.plant.force_sensor_noise_N = 1000.0;
  DigLoop loop(cfg, config::Scenario::bilayered);
  DigLoopOutcome outcome;
  {
    const EigenHeapForbidden forbidden;
    outcome = loop.run();
  }
  EXPECT_EQ(outcome.plan_samples_commanded, 200U);
  EXPECT_EQ(outcome.fault_samples, 0U);
  EXPECT_GT(outcome.soil_volume_m3, 0.0);
}

}  // namespace
}  // namespace excavator::scenario_tests
