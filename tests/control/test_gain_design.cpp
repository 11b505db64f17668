// PD gain design from a transient specification (Eq. (13) as a second-order system per joint):
// the paper's 10 % overshoot / 0.1 s settling must give ζ = 0.5912 and ωn = 67.66 rad/s.
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/gain_design.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::control {
namespace {

using testing::reference_configuration;

TEST(GainDesign, PaperSpecificationGivesThePapersDampingAndNaturalFrequency) {
  const GainDesign design = design_pd_gains({0.10, 0.1});
  ASSERT_EQ(design.status, GainDesignStatus::ok);
  // The paper's values, to its four significant figures.
  EXPECT_NEAR(design.gains.damping_ratio / 0.5912, 1.0, 1e-4) << design.gains.damping_ratio;
  EXPECT_NEAR(design.gains.natural_frequency_rad_s / 67.66, 1.0, 1e-4) << design.gains.natural_frequency_rad_s;
  EXPECT_NEAR(design.gains.kp_1_s2, design.gains.natural_frequency_rad_s * design.gains.natural_frequency_rad_s, 1e-9);
  EXPECT_NEAR(design.gains.kv_1_s, 2.0 * design.gains.damping_ratio * design.gains.natural_frequency_rad_s, 1e-12);
  // ζ·ωn = 4 / t_s exactly (the 2 % rule), so Kv = 2·ζ·ωn = 80 1/s.
  EXPECT_NEAR(design.gains.kv_1_s, 80.0, 1e-9);
  EXPECT_NEAR(design.gains.kp_1_s2, 4578.44, 0.01);
}

TEST(GainDesign, DampingRatioReproducesTheRequestedOvershoot) {
  // Peak overshoot of a second-order system: exp(−ζπ/√(1 − ζ²)).
  for (const double overshoot : {0.01, 0.05, 0.10, 0.25, 0.5, 0.9}) {
    for (const double settling : {0.05, 0.1, 1.0}) {
      const GainDesign d = design_pd_gains({overshoot, settling});
      ASSERT_EQ(d.status, GainDesignStatus::ok);
      const double zeta = d.gains.damping_ratio;
      ASSERT_GT(zeta, 0.0);
      ASSERT_LT(zeta, 1.0);
      EXPECT_NEAR(std::exp(-zeta * std::numbers::pi / std::sqrt(1.0 - zeta * zeta)), overshoot,
                  1e-12 * (1.0 + overshoot));
      EXPECT_NEAR(zeta * d.gains.natural_frequency_rad_s * settling, 4.0, 1e-12);
    }
  }
}

TEST(GainDesign, OvershootOutsideTheOpenUnitIntervalIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double overshoot : {0.0, 1.0, -0.1, 1.5, 10.0, nan}) {
    const GainDesign d = design_pd_gains({overshoot, 0.1});
    EXPECT_EQ(d.status, GainDesignStatus::overshoot_out_of_range) << "overshoot " << overshoot;
    EXPECT_EQ(d.gains.kp_1_s2, 0.0);
    EXPECT_EQ(d.gains.kv_1_s, 0.0);
  }
}

TEST(GainDesign, NonPositiveOrNonFiniteSettlingTimeIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double settling : {0.0, -0.1, nan, inf}) {
    const GainDesign d = design_pd_gains({0.1, settling});
    EXPECT_EQ(d.status, GainDesignStatus::settling_time_not_positive) << "settling " << settling;
    EXPECT_EQ(d.gains.kp_1_s2, 0.0);
  }
  EXPECT_STRNE(to_string(GainDesignStatus::overshoot_out_of_range),
               to_string(GainDesignStatus::settling_time_not_positive));
}

TEST(GainDesign, DefaultConfigurationGivesEveryJointThePapersGains) {
  const config::DigConfiguration& c = reference_configuration();
  EXPECT_EQ(c.controller.transient.overshoot_fraction, 0.10);
  EXPECT_EQ(c.controller.transient.settling_time_s, 0.1);
  ControllerSettings settings;
  ASSERT_TRUE(config::controller_settings(c.controller, settings));
  for (int j = 0; j < model::kJoints; ++j) {
    EXPECT_NEAR(std::sqrt(settings.gains.kp_1_s2(j)) / 67.66, 1.0, 1e-4) << "joint " << j + 2;
    EXPECT_NEAR(settings.gains.kv_1_s(j), 80.0, 1e-9) << "joint " << j + 2;
  }
}

}  // namespace
}  // namespace excavator::control
