// The free scenario moves the bucket along the same path with no soil at all: the plant feels no
// force, the controller expects none, and nothing is ever cut, although the tip passes through
// where the soil would be.
#include <algorithm>
#include <gtest/gtest.h>

#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {
namespace {

class FreeMotion : public ::testing::TestWithParam<DigCase> {
 protected:
  void SetUp() override { run_ = run_default_dig(GetParam()); }
  tools::SimulationRun run_;
};

TEST_P(FreeMotion, NoSoilForceIsFeltOrExpected) {
  ASSERT_EQ(run_.rows.size(), 200U);
  for (std::size_t k = 0; k < run_.rows.size(); ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    EXPECT_EQ(r.ft_N, 0.0) << "row " << k;
    EXPECT_EQ(r.fn_N, 0.0) << "row " << k;
    EXPECT_EQ(r.force_N.x(), 0.0) << "row " << k;
    EXPECT_EQ(r.force_N.y(), 0.0) << "row " << k;
    EXPECT_EQ(r.force_d_N.x(), 0.0) << "row " << k;
    EXPECT_EQ(r.force_d_N.y(), 0.0) << "row " << k;
    EXPECT_EQ(r.soil_volume_m3, 0.0) << "row " << k;
    EXPECT_EQ(r.bucket_mass_kg, 432.0) << "row " << k << ": the empty bucket of the reference machine";
    EXPECT_EQ(r.bucket_mass_d_kg, 432.0) << "row " << k;
  }
  EXPECT_EQ(run_.summary.soil_volume_m3, 0.0);
}

TEST_P(FreeMotion, TipPassesWhereTheSoilWouldBe) {
  // Zero force must come from the missing soil, not from a stroke that stays above the surface.
  double deepest_z_m = 0.0;
  for (const tools::SampleRecord& r : run_.rows) deepest_z_m = std::min(deepest_z_m, r.tip_m.y());
  EXPECT_LT(deepest_z_m, -1.50 - 0.25) << "soil surface at -1.50 m, planned depth 0.30 m";
}

TEST_P(FreeMotion, HasNoPaperTableAndRunsCleanly) {
  EXPECT_FALSE(run_.summary.paper_error_norm_over_n_rad.has_value()) << "the paper publishes no free-motion table";
  EXPECT_EQ(run_.summary.scenario, "free");
  EXPECT_EQ(run_.fault_samples, 0U);
  EXPECT_EQ(run_.saturated_commands, 0U);
  EXPECT_EQ(run_.end_stop_hits, 0U);
}

INSTANTIATE_TEST_SUITE_P(DefaultExcavator, FreeMotion,
                         ::testing::Values(DigCase{config::Scenario::free, model::CoriolisModel::full},
                                           DigCase{config::Scenario::free, model::CoriolisModel::neglected}),
                         DigCaseName());

}  // namespace
}  // namespace excavator::scenario_tests
