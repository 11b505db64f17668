// The taught plan file as the firmware loads it (firmware/program/stroke_plan.hpp): a good file
// becomes the controller's plan; every bad one is refused with file:line: reason; the
// configuration chooses it, and the default stays the planned stroke, bit for bit.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>

#include "firmware/config/config_file.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/program/stroke_plan.hpp"

namespace excavator::program {
namespace {

const std::string kHeader(kTaughtPlanHeader);

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "excavator-taught-plan-test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

// A row at time t with the given pose, at rest, no soil.
std::string row(double t, double th2 = 0.3, double th3 = -1.2, double th4 = -1.0, const std::string& tail = "") {
  return std::to_string(t) + "," + std::to_string(th2) + "," + std::to_string(th3) + "," + std::to_string(th4) +
         ",0.1,0,0,0,0,0,100,-50,0,0" + tail + "\n";
}

std::string error_of(const std::string& name, const std::string& text) {
  const config::DigConfiguration cfg = config::load_dig_configuration(std::nullopt);
  const std::filesystem::path file = write_file(name, text);
  try {
    (void)load_taught_plan(file, cfg);
  } catch (const SetupError& e) {
    const std::string what = e.what();
    return what.substr(file.parent_path().string().size() + 1);  // from the file's name on
  }
  return "";
}

TEST(TaughtPlanFile, AGoodFileIsThePlan) {
  const config::DigConfiguration cfg = config::load_dig_configuration(std::nullopt);
  const std::filesystem::path file =
      write_file("good.csv", "# a comment\n" + kHeader + "\n" + row(0.0) + row(0.01, 0.31) + row(0.02, 0.32));
  const auto plan = load_taught_plan(file, cfg);
  ASSERT_EQ(plan->samples(), 2U);
  EXPECT_EQ(plan->at(1).theta_rad, model::JointVector(0.31, -1.2, -1.0));
  EXPECT_EQ(plan->at(1).theta_dot_rad_s(0), 0.1);
  EXPECT_EQ(plan->at(2).theta_dot_rad_s, model::JointVector::Zero()) << "the last row is the rest pose";
  EXPECT_EQ(plan->at(0).expected_force_on_tip_N, model::PlaneVector(100.0, -50.0));
  EXPECT_EQ(plan->at(0).tip_m, model::tip_position_m(cfg.nominal, model::JointVector(0.3, -1.2, -1.0)));
}

TEST(TaughtPlanFile, EveryBadFileIsNamedWithLineAndReason) {
  const std::string h = kHeader + "\n";
  EXPECT_EQ(error_of("header.csv", "t_s,theta2_rad\n" + row(0.0)),
            "header.csv:1: expected the header line \"" + kHeader + "\"");
  EXPECT_EQ(error_of("fields.csv", h + row(0.0) + "0.01,1,2\n"), "fields.csv:3: 3 fields, expected 14");
  EXPECT_EQ(error_of("many.csv", h + row(0.0, 0.3, -1.2, -1.0, ",7")), "many.csv:2: more than 14 fields");
  EXPECT_EQ(error_of("number.csv", h + row(0.0) + "0.01,0.3,abc,-1,0,0,0,0,0,0,0,0,0,0\n"),
            "number.csv:3: field 3 ('abc') is not a number");
  EXPECT_EQ(error_of("nan.csv", h + row(0.0) + "0.01,0.3,-1.2,-1,nan,0,0,0,0,0,0,0,0,0\n"),
            "nan.csv:3: a value is not a finite number");
  EXPECT_EQ(error_of("grid.csv", h + row(0.0) + row(0.015)),
            "grid.csv:3: the sample is not at its time k * sample_period_s (timing.sample_period_s = 0.010000 s)");
  EXPECT_EQ(error_of("limit.csv", h + row(0.0) + row(0.01, 0.3, -2.9)),
            "limit.csv:3: a pose leaves the joint limits (theta3; see [model.joint_limits])");
  EXPECT_EQ(error_of("short.csv", h + row(0.0)), "short.csv:2: a taught plan needs at least two samples");
  EXPECT_EQ(error_of("empty.csv", "# nothing\n"), "empty.csv:1: no header line \"" + kHeader + "\" (an empty plan)");
  std::string long_plan = h;
  for (int k = 0; k <= 2048; ++k) long_plan += row(k * 0.01);
  EXPECT_EQ(error_of("long.csv", long_plan),
            "long.csv:2050: more than 2048 samples; the firmware's plan table holds at most that many");
  const config::DigConfiguration cfg = config::load_dig_configuration(std::nullopt);
  try {
    (void)load_taught_plan("/nonexistent/plan.csv", cfg);
    FAIL() << "expected a SetupError";
  } catch (const SetupError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/plan.csv: cannot read the taught plan", 0), 0U) << e.what();
  }
}

TEST(TaughtPlanFile, TheConfigurationChoosesTheTaughtPlanNextToItself) {
  const std::filesystem::path plan = write_file("chosen.csv", kHeader + "\n" + row(0.0, 0.25) + row(0.01, 0.26));
  const std::filesystem::path toml =
      write_file("repeat.toml", "[trajectory]\nsource = \"taught\"\ntaught_plan_file = \"chosen.csv\"\n");
  const config::DigConfiguration cfg = config::load_dig_configuration(toml);
  EXPECT_EQ(cfg.trajectory_choice.taught_plan_file, plan.string());
  const auto loaded = plan_stroke(cfg, config::Scenario::homogeneous);
  // The plant starts where the plan starts (excavator-plant and excavator-sim take at(0)).
  EXPECT_EQ(loaded->at(0).theta_rad, model::JointVector(0.25, -1.2, -1.0));
}

TEST(TaughtPlanFile, TaughtWithoutAFileIsAConfigurationError) {
  try {
    (void)config::load_dig_configuration_from_text("[trajectory]\nsource = \"taught\"\n", "t.toml");
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "trajectory.taught_plan_file");
    EXPECT_NE(std::string(e.what()).find("must name the plan file"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)config::load_dig_configuration_from_text("[trajectory]\nsource = \"learned\"\n", "t.toml"),
               config::ConfigError);
}

TEST(TaughtPlanFile, TheDefaultIsThePlannedStrokeBitForBit) {
  const config::DigConfiguration cfg = config::load_dig_configuration(std::nullopt);
  EXPECT_EQ(cfg.trajectory_choice.source, config::TrajectorySource::planned);
  const auto plan = plan_stroke(cfg, config::Scenario::homogeneous);
  auto direct = std::make_unique<control::DesiredTrajectory>();
  ASSERT_EQ(control::build_desired_trajectory(cfg.nominal, cfg.trajectory,
                                              config::expected_soil(cfg, config::Scenario::homogeneous),
                                              cfg.timing.sample_period_s, *direct)
                .status,
            control::TrajectoryStatus::ok);
  ASSERT_EQ(plan->samples(), direct->samples());
  for (std::size_t k = 0; k <= plan->samples(); ++k) {
    EXPECT_EQ(plan->at(k).theta_rad, direct->at(k).theta_rad);
    EXPECT_EQ(plan->at(k).theta_ddot_rad_s2, direct->at(k).theta_ddot_rad_s2);
    EXPECT_EQ(plan->at(k).expected_force_on_tip_N, direct->at(k).expected_force_on_tip_N);
  }
}

}  // namespace
}  // namespace excavator::program
