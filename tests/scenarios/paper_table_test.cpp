// The paper's table (Andrade-Cetto & Koivo, "Simulations"): ‖e_i‖₂/N for θ2, θ3, θ4 over the
// N = 200 samples must be at or below the published value for both soils, with the full and the
// reduced controller model. The reference numbers are typed in from the paper (issue #2), not
// taken from the code under test.
#include <gtest/gtest.h>

#include <array>

#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {
namespace {

using Norms = std::array<double, 3>;

constexpr Norms kPaperHomogeneous_rad{1.0825e-4, 6.2551e-4, 7.5729e-5};
constexpr Norms kPaperBilayered_rad{6.8592e-5, 5.9203e-4, 7.2126e-5};
constexpr std::size_t kPaperSamples = 200;  // 2.00 s at 0.01 s

Norms paper_norms(config::Scenario scenario) {
  return scenario == config::Scenario::homogeneous ? kPaperHomogeneous_rad : kPaperBilayered_rad;
}

class PaperTable : public ::testing::TestWithParam<DigCase> {};

TEST_P(PaperTable, EveryJointErrorNormIsAtOrBelowThePapersValue) {
  const tools::SimulationRun run = run_default_dig(GetParam());
  const Norms paper = paper_norms(GetParam().scenario);
  ASSERT_EQ(run.summary.samples, kPaperSamples);
  const char* joints[] = {"theta2", "theta3", "theta4"};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(run.summary.error_norm_over_n_rad[i], paper[i])
        << joints[i] << ": ||e||2/N = " << run.summary.error_norm_over_n_rad[i] << " rad, paper " << paper[i];
  }
}

TEST_P(PaperTable, SummaryCarriesThePapersNumbersAndTheModelUsed) {
  const tools::SimulationRun run = run_default_dig(GetParam());
  ASSERT_TRUE(run.summary.paper_error_norm_over_n_rad.has_value());
  const Norms paper = paper_norms(GetParam().scenario);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ((*run.summary.paper_error_norm_over_n_rad)[i], paper[i]) << "joint " << i;
  EXPECT_EQ(run.summary.reduced_model, GetParam().controller_model == model::CoriolisModel::neglected);
  EXPECT_EQ(run.summary.scenario, config::to_string(GetParam().scenario));
  EXPECT_TRUE(tools::meets_paper_table(run.summary));
}

TEST_P(PaperTable, StrokeRunsWithoutFaultsSaturationOrEndStops) {
  const tools::SimulationRun run = run_default_dig(GetParam());
  EXPECT_EQ(run.fault_samples, 0U) << "samples whose control status was not ok";
  EXPECT_EQ(run.saturated_commands, 0U) << "samples where a cylinder command hit its force limit";
  EXPECT_EQ(run.end_stop_hits, 0U) << "plant subintervals with a joint on an end stop";
}

INSTANTIATE_TEST_SUITE_P(DefaultExcavator, PaperTable, ::testing::ValuesIn(paper_cases()), DigCaseName());

}  // namespace
}  // namespace excavator::scenario_tests
