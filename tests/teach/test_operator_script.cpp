// The operator script (tools/teleop/operator_script.hpp): what a good script plays, and the
// file:line: reason of every bad line.
#include <array>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

#include "tools/teleop/keyboard_joystick.hpp"
#include "tools/teleop/operator_script.hpp"

namespace excavator::teleop {
namespace {

OperatorScript parse(const std::string& text) {
  std::istringstream in(text);
  return OperatorScript::parse(in, "ops.csv");
}

// The message of the error `text` raises ("" when it parses).
std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const OperatorScriptError& e) {
    return e.what();
  }
  return "";
}

TEST(OperatorScript, DeflectionsAreHeldFromTheirRowToTheNext) {
  const OperatorScript s = parse(
      "# a comment\n"
      "t_s,boom,arm,bucket\n"
      "0,0.5,-1,0\n"
      "\n"
      "0.25, -0.5 ,+1,0.125\r\n"
      "1.0,0,0,0\n");
  ASSERT_EQ(s.rows().size(), 3U);
  EXPECT_DOUBLE_EQ(s.duration_s(), 1.0);
  EXPECT_EQ(s.deflection_at(0.0), model::JointVector(0.5, -1.0, 0.0));
  EXPECT_EQ(s.deflection_at(0.24), model::JointVector(0.5, -1.0, 0.0));
  // 25 samples of 0.01 s land a rounding error below 0.25: the row still takes effect there.
  EXPECT_EQ(s.deflection_at(25 * 0.01), model::JointVector(-0.5, 1.0, 0.125));
  EXPECT_EQ(s.deflection_at(0.99), model::JointVector(-0.5, 1.0, 0.125));
  EXPECT_EQ(s.deflection_at(1.0), model::JointVector::Zero()) << "the last row ends the script";
  EXPECT_EQ(s.deflection_at(5.0), model::JointVector::Zero());
  EXPECT_EQ(s.deflection_at(0.1), model::JointVector(0.5, -1.0, 0.0)) << "asked backwards, still right";
}

TEST(OperatorScript, EveryBadLineIsNamedWithItsReason) {
  const std::string header = "t_s,boom,arm,bucket\n";
  EXPECT_EQ(error_of("t,boom,arm,bucket\n0,0,0,0\n1,0,0,0\n"),
            "ops.csv:1: expected the header line \"t_s,boom,arm,bucket\"");
  EXPECT_EQ(error_of(header + "0,0,0\n"), "ops.csv:2: 3 field(s), expected 4 (t_s,boom,arm,bucket)");
  EXPECT_EQ(error_of(header + "0,0,0,0,0\n"), "ops.csv:2: more than 4 fields, expected 4 (t_s,boom,arm,bucket)");
  EXPECT_EQ(error_of(header + "0,0,x,0\n"), "ops.csv:2: arm ('x') is not a finite number");
  EXPECT_EQ(error_of(header + "0,0,,0\n"), "ops.csv:2: arm ('') is not a finite number");
  EXPECT_EQ(error_of(header + "0,nan,0,0\n"), "ops.csv:2: boom ('nan') is not a finite number");
  EXPECT_EQ(error_of(header + "0,0,0,1.5\n"), "ops.csv:2: bucket deflection 1.500000 is outside [-1, 1]");
  EXPECT_EQ(error_of(header + "0.5,0,0,0\n1,0,0,0\n"), "ops.csv:2: the first row must be at t_s = 0");
  EXPECT_EQ(error_of(header + "0,0,0,0\n1,0,0,0\n1,0,0,0\n"),
            "ops.csv:4: t_s 1.000000 is not after the previous row's 1.000000");
  EXPECT_EQ(error_of(header + "0,1,0,0\n1,0,0.5,0\n"),
            "ops.csv:3: the last row ends the script: its deflections must be 0,0,0");
  EXPECT_EQ(error_of(header + "0,0,0,0\n"), "ops.csv:2: a script needs at least two rows (the last one ends it)");
  EXPECT_EQ(error_of("# nothing\n"), "ops.csv:1: no header line \"t_s,boom,arm,bucket\"");
  EXPECT_EQ(error_of(header + "0,0,0,0\n20.5,0,0,0\n"),
            "ops.csv:3: t_s 20.500000 is beyond the longest script, 20 s (the taught plan must fit the firmware's "
            "plan table)");
  EXPECT_EQ(error_of(header + std::string(2000, '0') + "\n"), "ops.csv:2: line longer than 1024 characters");
}

TEST(OperatorScript, AMissingFileIsNamed) {
  try {
    (void)OperatorScript::read_file("/nonexistent/ops.csv");
    FAIL() << "expected an OperatorScriptError";
  } catch (const OperatorScriptError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/ops.csv: cannot read the operator script", 0), 0U) << e.what();
  }
}

TEST(OperatorScript, TheShippedScriptParses) {
  const OperatorScript s = OperatorScript::read_file(EXCAVATOR_SOURCE_DIR "/config/teach/operator-dig.csv");
  EXPECT_GT(s.duration_s(), 2.0);
  EXPECT_LE(s.duration_s(), kMaxOperatorScript_s);
}

// The keyboard's latching levers: a quarter of the travel per press, within full travel.
TEST(KeyboardJoystick, KeysMoveTheLeversByQuartersCentreAndEnd) {
  std::array<int, 3> quarters{0, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(KeyboardJoystick::apply_key('w', quarters));
  EXPECT_FALSE(KeyboardJoystick::apply_key('d', quarters));
  EXPECT_FALSE(KeyboardJoystick::apply_key('r', quarters));
  EXPECT_FALSE(KeyboardJoystick::apply_key('x', quarters));  // not a lever key: nothing
  EXPECT_EQ(quarters, (std::array<int, 3>{4, -1, 1})) << "the boom stops at full travel";
  EXPECT_FALSE(KeyboardJoystick::apply_key(' ', quarters));
  EXPECT_EQ(quarters, (std::array<int, 3>{0, 0, 0}));
  EXPECT_FALSE(KeyboardJoystick::apply_key('s', quarters));
  EXPECT_TRUE(KeyboardJoystick::apply_key('q', quarters));
  EXPECT_EQ(quarters, (std::array<int, 3>{0, 0, 0})) << "ending the dig centres the levers";
}

}  // namespace
}  // namespace excavator::teleop
