// The configuration keys of the robust law and of the true soil (config/default.toml
// [controller], [controller.robust], [plant.soil.*]): what they set, and the refusals, each
// naming the file, the line and the key.
#include <gtest/gtest.h>
#include <string>

#include "firmware/config/config_file.hpp"

namespace excavator::config {
namespace {

::testing::AssertionResult refused_with(const std::string& toml, const std::string& expected_part) {
  try {
    (void)load_dig_configuration_from_text(toml, "user.toml");
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    if (message.find(expected_part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "refused with \"" << message << "\", expected \"" << expected_part << "\"";
  }
  return ::testing::AssertionFailure() << "accepted, expected \"" << expected_part << "\"";
}

TEST(RobustLawConfig, TheDefaultLawIsThePapersAndTheRobustParametersAreThoseDocumented) {
  const DigConfiguration c = load_dig_configuration_from_text("", "user.toml");
  EXPECT_EQ(c.controller.law, control::ControlLaw::paper);
  EXPECT_EQ(c.controller.robust.actuator_time_constant_s, 0.010);
  EXPECT_EQ(c.controller.robust.overshoot_fraction, 0.10);
  EXPECT_EQ(c.controller.robust.settling_time_s, 0.1);
  EXPECT_EQ(c.controller.robust.observer_bandwidth_rad_s, 300.0);
  EXPECT_FALSE(c.plant.soil.set) << "no overlay: the plant digs in the expected soil";
  control::ControllerSettings s;
  ASSERT_TRUE(controller_settings(c.controller, s));
  EXPECT_EQ(s.law, control::ControlLaw::paper);
}

TEST(RobustLawConfig, LawRobustReachesTheControllerSettings) {
  const DigConfiguration c = load_dig_configuration_from_text(
      "[controller]\nlaw = \"robust\"\n[controller.robust]\nactuator_time_constant_s = 0.03\n", "user.toml");
  control::ControllerSettings s;
  ASSERT_TRUE(controller_settings(c.controller, s));
  EXPECT_EQ(s.law, control::ControlLaw::robust);
  EXPECT_EQ(s.robust.actuator_time_constant_s, 0.03);
}

TEST(RobustLawConfig, AnUnknownLawIsRefusedListingTheTwo) {
  EXPECT_TRUE(
      refused_with("[controller]\nlaw = \"adaptive\"\n",
                   "user.toml:2: key 'controller.law' must be one of \"paper\", \"robust\" (got \"adaptive\")"));
}

TEST(RobustLawConfig, OutOfRangeRobustParametersAreRefusedNamingFileLineAndKey) {
  EXPECT_TRUE(refused_with("[controller.robust]\nactuator_time_constant_s = -0.01\n",
                           "user.toml:2: key 'controller.robust.actuator_time_constant_s' must lie in [0, 1]"));
  EXPECT_TRUE(refused_with("[controller.robust]\nobserver_bandwidth_rad_s = 0\n",
                           "user.toml:2: key 'controller.robust.observer_bandwidth_rad_s' must lie in (0,"));
  EXPECT_TRUE(refused_with("[controller.robust]\nobserver_bandwidth_rad_s = 5000\n",
                           "key 'controller.robust.observer_bandwidth_rad_s' must lie in (0, 3141.59]"));
  EXPECT_TRUE(refused_with("[controller.robust]\nactuator_pole_z = 1.0\n",
                           "user.toml:2: key 'controller.robust.actuator_pole_z' must lie in [-0.99, 0.99]"));
  EXPECT_TRUE(refused_with("[controller.robust]\ndisturbance_rejection = 1.5\n",
                           "key 'controller.robust.disturbance_rejection' must lie in [0, 1]"));
  EXPECT_TRUE(refused_with("[controller.robust]\noverhoot_fraction = 0.1\n",
                           "user.toml:2: unknown key 'controller.robust.overhoot_fraction'"));
}

TEST(RobustLawConfig, PlantSoilOverlaySetsTheTrueSoilAndLeavesTheExpectedOne) {
  const DigConfiguration c = load_dig_configuration_from_text(
      "[plant.soil.silty_clay]\ncutting_resistance_N_m2 = 1.56e5\ndensity_kg_m3 = 2340\n"
      "[plant.soil.lower_layer]\nfilling_resistance_N_m3 = 1.17e5\n",
      "user.toml");
  EXPECT_TRUE(c.plant.soil.set);
  EXPECT_EQ(c.plant.soil.silty_clay.cutting_resistance_N_m2, 1.56e5);
  EXPECT_EQ(c.plant.soil.silty_clay.density_kg_m3, 2340.0);
  EXPECT_EQ(c.plant.soil.silty_clay.filling_resistance_N_m3, 6.0e4) << "not overlaid: [soil.silty_clay]'s";
  EXPECT_EQ(c.plant.soil.silty_clay.friction_coefficient, 0.4);
  EXPECT_EQ(c.plant.soil.lower_layer.filling_resistance_N_m3, 1.17e5);
  EXPECT_EQ(c.plant.soil.lower_layer.cutting_resistance_N_m2, 2.4e5);
  EXPECT_EQ(c.soil.silty_clay.cutting_resistance_N_m2, 1.2e5) << "the controller still expects silty clay";
  EXPECT_EQ(c.soil.lower_layer.filling_resistance_N_m3, 9.0e4);
}

TEST(RobustLawConfig, PlantSoilOverlayIsRangeCheckedAndOnlyItsThreeKeysExist) {
  EXPECT_TRUE(refused_with("[plant.soil.silty_clay]\ndensity_kg_m3 = -1\n",
                           "user.toml:2: key 'plant.soil.silty_clay.density_kg_m3' must lie in [0, 100000] (got -1)"));
  EXPECT_TRUE(refused_with("\n[plant.soil.lower_layer]\ncutting_resistance_N_m2 = \"hard\"\n",
                           "user.toml:3: key 'plant.soil.lower_layer.cutting_resistance_N_m2' must be a number"));
  EXPECT_TRUE(refused_with("[plant.soil.silty_clay]\nfriction_coefficient = 0.5\n",
                           "user.toml:2: unknown key 'plant.soil.silty_clay.friction_coefficient'"));
  EXPECT_TRUE(refused_with("[plant.soil.clay]\ndensity_kg_m3 = 2000\n", "unknown key 'plant.soil.clay.density_kg_m3'"));
}

}  // namespace
}  // namespace excavator::config
