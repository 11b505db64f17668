// The robust law (controller.law = "robust", docs/CONTROL.md) in process, under every condition
// of docs/ROBUSTNESS.md at once (config/studies/robust_combined_mass_{plus,minus}_10pct.toml:
// 10 ms actuator lag, every link's mass and inertia 10 % off, soil 30 % stiffer and heavier,
// 2^-16 rev encoders, 1 kN force-sensor noise), must meet the paper's table in both soils, with
// no command saturated and no heap allocation in the loop. The paper's law, on the same machine,
// must not (this is what the second law is for).
#include <array>
#include <gtest/gtest.h>
#include <string>

#include "firmware/config/config_file.hpp"
#include "hal/os/allocation_counter.hpp"
#include "tools/common/paper_reference.hpp"
#include "tools/excavator_sim/simulation.hpp"

namespace excavator::scenario_tests {
namespace {

struct StudyCase {
  const char* study;  // file in config/studies/
  config::Scenario scenario;
};

std::string study_path(const char* study) {
  return std::string(EXCAVATOR_SOURCE_DIR) + "/config/studies/" + study + ".toml";
}

std::string name_of(const StudyCase& c) {
  return std::string(c.study).substr(std::string("robust_").size()) + "_" + config::to_string(c.scenario);
}

class RobustLawCombined : public ::testing::TestWithParam<StudyCase> {};

TEST_P(RobustLawCombined, MeetsThePapersTableUnderEveryConditionAtOnce) {
  const config::DigConfiguration cfg = config::load_dig_configuration(study_path(GetParam().study));
  ASSERT_EQ(cfg.controller.law, control::ControlLaw::robust);
  ASSERT_EQ(cfg.plant.actuator, config::ActuatorKind::first_order);
  ASSERT_TRUE(cfg.plant.soil.set) << "the study must overlay the true soil";
  const tools::SimulationRun run = tools::run_simulation(cfg, GetParam().scenario);
  const auto paper = tools::paper_error_norm_over_n_rad(GetParam().scenario);
  ASSERT_TRUE(paper.has_value());
  const char* joints[] = {"theta2", "theta3", "theta4"};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(run.summary.error_norm_over_n_rad[i], (*paper)[i])
        << joints[i] << ": ||e||2/N = " << run.summary.error_norm_over_n_rad[i] << " rad, paper " << (*paper)[i];
  }
  EXPECT_EQ(run.saturated_commands, 0U);
  EXPECT_EQ(run.end_stop_hits, 0U);
  EXPECT_EQ(run.fault_samples, 0U);
  ASSERT_TRUE(hal::os::heap_allocations_counted()) << "the allocation counter is not linked into this binary";
  EXPECT_EQ(run.summary.heap_allocations_in_loop, 0U);
}

TEST_P(RobustLawCombined, ThePapersLawFailsTheSameMachine) {
  config::DigConfiguration cfg = config::load_dig_configuration(study_path(GetParam().study));
  cfg.controller.law = control::ControlLaw::paper;
  const tools::SimulationRun run = tools::run_simulation(cfg, GetParam().scenario);
  EXPECT_FALSE(tools::meets_paper_table(run.summary)) << "the combined condition no longer tests anything";
}

INSTANTIATE_TEST_SUITE_P(BothSoilsBothMassErrors, RobustLawCombined,
                         ::testing::Values(StudyCase{"robust_combined_mass_plus_10pct", config::Scenario::homogeneous},
                                           StudyCase{"robust_combined_mass_plus_10pct", config::Scenario::bilayered},
                                           StudyCase{"robust_combined_mass_minus_10pct", config::Scenario::homogeneous},
                                           StudyCase{"robust_combined_mass_minus_10pct", config::Scenario::bilayered}),
                         [](const ::testing::TestParamInfo<StudyCase>& param_info) {
                           return name_of(param_info.param);
                         });

}  // namespace
}  // namespace excavator::scenario_tests
