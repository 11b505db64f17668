// The paper's law must not change: its default digs give the very ‖e_i‖₂/N recorded here, to
// the last bit, for both soils and both controller models. The figures are those of
// excavator-sim --scenario S [--reduced-model] since the model's sines and cosines come from the
// angle-sum identities and D⁻¹ from its closed form (docs/PERFORMANCE.md): a change of the
// arithmetic moves them by up to 1.4 %, so any further change must update them knowingly.
//
// Bit-for-bit holds where glibc's libm takes its fused-multiply-add variants (x86-64 CPUs with
// FMA, aarch64: tests/cross/cross_determinism.py explains the two families). Elsewhere one-ulp
// differences of sin/cos are amplified by the closed loop by up to 3.3 % (measured there), so
// the figures are compared within 5 %: still far tighter than any change of the law moves them.
#include <array>
#include <gtest/gtest.h>

#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {
namespace {

using Norms = std::array<double, 3>;

struct RecordedFigures {
  DigCase dig_case;
  Norms error_norm_over_n_rad;
};

bool libm_family_of_the_recording() {
#if defined(__aarch64__)
  return true;
#elif defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("fma") != 0;
#else
  return false;
#endif
}

class PaperLawFigures : public ::testing::TestWithParam<RecordedFigures> {};

TEST_P(PaperLawFigures, DefaultDigGivesTheRecordedErrorNormsExactly) {
  const RecordedFigures& recorded = GetParam();
  ASSERT_EQ(configuration_for(recorded.dig_case.controller_model).controller.law, control::ControlLaw::paper)
      << "the default law must stay the paper's";
  const tools::SimulationRun run = run_default_dig(recorded.dig_case);
  const bool exact = libm_family_of_the_recording();
  const char* joints[] = {"theta2", "theta3", "theta4"};
  for (std::size_t i = 0; i < 3; ++i) {
    const double expected = recorded.error_norm_over_n_rad[i];
    const double got = run.summary.error_norm_over_n_rad[i];
    if (exact) {
      EXPECT_EQ(got, expected) << joints[i] << ": the paper's law changed (" << case_name(recorded.dig_case) << ")";
    } else {
      EXPECT_NEAR(got, expected, 0.05 * expected) << joints[i] << " (" << case_name(recorded.dig_case) << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    BothSoilsBothModels, PaperLawFigures,
    ::testing::Values(RecordedFigures{{config::Scenario::homogeneous, model::CoriolisModel::full},
                                      {8.350141748157133e-06, 1.3062612807980546e-05, 3.1069483869240645e-05}},
                      RecordedFigures{{config::Scenario::bilayered, model::CoriolisModel::full},
                                      {7.537450543046785e-06, 1.4015986881085902e-05, 3.3828211773958296e-05}},
                      RecordedFigures{{config::Scenario::homogeneous, model::CoriolisModel::neglected},
                                      {7.89871278820222e-06, 1.3916288196020193e-05, 3.432231164518323e-05}},
                      RecordedFigures{{config::Scenario::bilayered, model::CoriolisModel::neglected},
                                      {7.3033938454334215e-06, 1.3793880886814941e-05, 3.892824680817847e-05}}),
    [](const ::testing::TestParamInfo<RecordedFigures>& param_info) { return case_name(param_info.param.dig_case); });

}  // namespace
}  // namespace excavator::scenario_tests
