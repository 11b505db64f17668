// The rehearsal excavator-controller runs before its loop (firmware/program/dig_rehearsal.hpp):
// it must run the whole dig through the hand-over, and leave nothing behind in the controller
// the real dig then uses.
#include <gtest/gtest.h>
#include <vector>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/dig_task.hpp"
#include "firmware/control/digging_controller.hpp"
#include "firmware/program/dig_rehearsal.hpp"
#include "tests/support/controller_rig.hpp"

namespace excavator::program {
namespace {

using hal::io::ControllerState;

struct Law {
  explicit Law(const config::DigConfiguration& config) : cfg(config) {
    if (!config::controller_settings(cfg.controller, settings)) throw std::runtime_error("controller settings");
    controller = std::make_unique<control::DiggingController>(cfg.nominal, settings);
  }
  config::DigConfiguration cfg;
  control::ControllerSettings settings;
  std::unique_ptr<control::DiggingController> controller;
};

/// The commands a fresh DigTask computes from a fixed, slightly perturbed sequence of readings:
/// a fingerprint of everything the controller's state could carry over.
std::vector<model::CylinderForces> commands_of(const control::DiggingController& controller,
                                               const control::DesiredTrajectory& plan,
                                               const config::DigConfiguration& cfg) {
  control::DigTask task(controller, plan, cfg.timing.subintervals_per_sample(), cfg.timing.subinterval_s,
                        cfg.timing.hold_before_dig_samples);
  std::vector<model::CylinderForces> commands;
  for (std::uint64_t tick = 0; tick < 1500; ++tick) {
    hal::io::SensorReading reading;
    const std::size_t sample = tick / 10 < 10 ? 0 : tick / 10 - 10;
    reading.theta_rad = plan.at(sample).theta_rad.array() + 1e-3;
    reading.bucket_force.tangential_N = tick > 300 ? 2000.0 : 0.0;
    control::ControlOutput out;
    if (task.on_subinterval(tick, reading, out)) commands.push_back(out.command_N);
  }
  return commands;
}

TEST(DigRehearsalTest, RunsTheWholeDigOfEveryScenarioThroughTheHandOver) {
  const config::DigConfiguration& cfg = test_support::default_configuration();
  const Law law(cfg);
  for (const config::Scenario scenario :
       {config::Scenario::homogeneous, config::Scenario::bilayered, config::Scenario::free}) {
    const auto plan = test_support::plan_stroke(cfg, scenario);
    const RehearsalReport report = rehearse_dig(*law.controller, *plan, cfg);
    EXPECT_TRUE(report.ran);
    EXPECT_EQ(report.final_state, ControllerState::finished) << config::to_string(scenario);
    // The stand-in plant is there from tick 0 and the hold starts at tick 1 (its first set
    // completes there): 10 hold + 200 plan + 10 end-hold samples, the 220th at tick 1 + 2190,
    // and the locked answer read at the tick after it.
    EXPECT_EQ(report.commands, 220U) << config::to_string(scenario);
    EXPECT_EQ(report.ticks, 2193U) << config::to_string(scenario);
  }
}

TEST(DigRehearsalTest, LeavesTheControllerAsItWas) {
  const config::DigConfiguration& cfg = test_support::default_configuration();
  const Law law(cfg);
  const auto plan = test_support::plan_stroke(cfg, config::Scenario::bilayered);
  const std::vector<model::CylinderForces> before = commands_of(*law.controller, *plan, cfg);
  const RehearsalReport report = rehearse_dig(*law.controller, *plan, cfg);
  ASSERT_EQ(report.final_state, ControllerState::finished);
  const std::vector<model::CylinderForces> after = commands_of(*law.controller, *plan, cfg);
  ASSERT_EQ(before.size(), 150U);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t k = 0; k < before.size(); ++k) {
    // Bit for bit: the same arithmetic on the same inputs.
    ASSERT_EQ(after[k], before[k]) << "sample " << k;
  }
}

}  // namespace
}  // namespace excavator::program
