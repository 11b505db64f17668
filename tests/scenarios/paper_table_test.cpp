// The paper's table (Andrade-Cetto & Koivo, "Simulations"): ‖e_i‖₂/N for θ2, θ3, θ4 over the
// N = 200 samples must be at or below the published value for both soils, with the full and the
// reduced controller model. The reference numbers are typed in once, from the paper, in
// tools/common/paper_reference.toml; this test reads them from the copy built into it.
#include <array>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>

#include "tests/scenarios/simulated_dig.hpp"
#include "tools/common/paper_reference.hpp"

namespace excavator::scenario_tests {
namespace {

using Norms = std::array<double, 3>;

Norms paper_norms(config::Scenario scenario) {
  const auto& table = tools::paper_reference().error_norm_over_n_rad;
  const auto found = table.find(config::to_string(scenario));
  if (found == table.end()) {
    ADD_FAILURE() << "tools/common/paper_reference.toml has no table for " << config::to_string(scenario);
    return {};
  }
  return found->second;
}

TEST(PaperReference, BuiltInFileHoldsThePapersTableForBothSoilsAndNoneForFreeMotion) {
  const tools::PaperReference& paper = tools::paper_reference();
  EXPECT_EQ(paper.samples, 200U) << "N = 200 samples (2.00 s at 0.01 s)";
  EXPECT_NE(paper.citation.find("Andrade-Cetto"), std::string::npos) << paper.citation;
  EXPECT_EQ(paper.section, "Simulations");
  EXPECT_EQ(paper.error_norm_over_n_rad.size(), 2U);
  EXPECT_TRUE(tools::paper_error_norm_over_n_rad(config::Scenario::homogeneous).has_value());
  EXPECT_TRUE(tools::paper_error_norm_over_n_rad(config::Scenario::bilayered).has_value());
  EXPECT_FALSE(tools::paper_error_norm_over_n_rad(config::Scenario::free).has_value());
}

::testing::AssertionResult refused_with(const std::string& toml, const std::string& expected_part) {
  try {
    tools::parse_paper_reference(toml, "paper.toml");
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    if (message.find(expected_part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "refused with \"" << message << "\", expected \"" << expected_part << "\"";
  }
  return ::testing::AssertionFailure() << "accepted, expected \"" << expected_part << "\"";
}

TEST(PaperReference, AMalformedFileIsRefusedNamingTheKey) {
  const std::string head = "citation = \"c\"\nsection = \"s\"\nsamples = 200\n[error_norm_over_n_rad]\n";
  EXPECT_NO_THROW(tools::parse_paper_reference(head + "homogeneous = [1e-4, 2e-4, 3e-4]\n", "paper.toml"));
  EXPECT_TRUE(refused_with(head + "homogeneous = [1e-4, 2e-4]\n",
                           "paper.toml: line 5: error_norm_over_n_rad.homogeneous: expected a list of 3 numbers"));
  EXPECT_TRUE(refused_with(head + "homogeneous = [1e-4, -2e-4, 3e-4]\n",
                           "paper.toml: line 5: error_norm_over_n_rad.homogeneous[1]: expected a finite positive "
                           "number"));
  EXPECT_TRUE(refused_with(head + "clay = [1e-4, 2e-4, 3e-4]\n",
                           "paper.toml: line 5: error_norm_over_n_rad.clay: not a scenario"));
  EXPECT_TRUE(refused_with("citation = \"c\"\nsection = \"s\"\nsamples = 2.5\n",
                           "paper.toml: samples: expected a positive integer"));
  EXPECT_TRUE(refused_with("citation = \"c\"\nsection = \"s\"\nsamples = 200\n",
                           "paper.toml: error_norm_over_n_rad: expected a table of scenarios"));
  EXPECT_TRUE(refused_with("section = \"s\"\n", "paper.toml: citation: expected a string"));
  EXPECT_TRUE(refused_with("samples = = 1", "paper.toml: 1:"));
  EXPECT_TRUE(refused_with("samples = = 1", ": not valid TOML: "));
}

class PaperTable : public ::testing::TestWithParam<DigCase> {};

TEST_P(PaperTable, EveryJointErrorNormIsAtOrBelowThePapersValue) {
  const tools::SimulationRun run = run_default_dig(GetParam());
  const Norms paper = paper_norms(GetParam().scenario);
  ASSERT_EQ(run.summary.samples, tools::paper_reference().samples);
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
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ((*run.summary.paper_error_norm_over_n_rad)[i], paper[i]) << "joint " << i;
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
