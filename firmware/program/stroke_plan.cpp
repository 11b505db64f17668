#include "firmware/program/stroke_plan.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "firmware/control/taught_trajectory.hpp"

namespace excavator::program {

namespace {

std::unique_ptr<control::DesiredTrajectory> planned_stroke(const config::DigConfiguration& config,
                                                           config::Scenario scenario) {
  auto plan = std::make_unique<control::DesiredTrajectory>();  // large table: heap, not stack
  const control::TrajectoryBuild build = control::build_desired_trajectory(
      config.nominal, config.trajectory, config::expected_soil(config, scenario), config.timing.sample_period_s, *plan);
  if (build.status != control::TrajectoryStatus::ok) {
    throw SetupError(
        std::string("cannot plan the stroke: ") + control::to_string(build.status) + " at sample " +
        std::to_string(build.failed_sample) +
        (build.violated_joint >= 0 ? " (joint theta" + std::to_string(build.violated_joint + 2) + ")" : "") +
        "; check trajectory.start_m, trajectory.end_m, trajectory.depth_m and the model's link lengths"
        " and joint limits");
  }
  return plan;
}

// The taught plan's columns, in kTaughtPlanHeader's order.
constexpr std::size_t kTaughtPlanColumns = 14;
// A row is 14 numbers: anything much longer is not a plan row (and is not read whole).
constexpr std::size_t kMaxTaughtPlanLineLength = 4096;

std::string trimmed(const std::string& line) {
  const std::size_t end = line.find_last_not_of(" \t\r");
  return end == std::string::npos ? std::string() : line.substr(0, end + 1);
}

// Splits `line` at commas into exactly kTaughtPlanColumns numbers; the reason when it cannot.
bool parse_row(const std::string& line, std::array<double, kTaughtPlanColumns>& values, std::string& reason) {
  std::size_t column = 0;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    if (column == kTaughtPlanColumns) {
      reason = "more than " + std::to_string(kTaughtPlanColumns) + " fields";
      return false;
    }
    std::size_t first = begin;
    std::size_t last = end;
    while (first < last && (line[first] == ' ' || line[first] == '\t')) ++first;
    while (last > first && (line[last - 1] == ' ' || line[last - 1] == '\t')) --last;
    double v = 0.0;
    const char* from = line.data() + first;
    const char* to = line.data() + last;
    if (from < to && *from == '+') ++from;  // from_chars takes no '+'
    const auto [ptr, error] = std::from_chars(from, to, v);
    if (first == last || error != std::errc() || ptr != to) {
      reason = "field " + std::to_string(column + 1) + " ('" + line.substr(first, last - first) + "') is not a number";
      return false;
    }
    values[column++] = v;
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (column != kTaughtPlanColumns) {
    reason = std::to_string(column) + " fields, expected " + std::to_string(kTaughtPlanColumns);
    return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<control::DesiredTrajectory> load_taught_plan(const std::filesystem::path& file,
                                                             const config::DigConfiguration& config) {
  const std::string name = file.string();
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (error || status.type() != std::filesystem::file_type::regular) {
    throw SetupError(name + ": cannot read the taught plan (" +
                     (error ? error.message() : std::string("not a regular file")) +
                     "); check trajectory.taught_plan_file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SetupError(name + ": cannot open the taught plan; check trajectory.taught_plan_file");
  const auto fail = [&name](std::size_t line, const std::string& reason) {
    throw SetupError(name + ":" + std::to_string(line) + ": " + reason);
  };

  std::vector<control::TaughtSample> samples;
  std::vector<std::size_t> lines;  // the file line of each sample, for the builder's verdict
  std::string raw;
  std::size_t line_number = 0;
  bool header_seen = false;
  while (std::getline(in, raw)) {
    ++line_number;
    if (raw.size() > kMaxTaughtPlanLineLength) fail(line_number, "line longer than 4096 characters");
    const std::string line = trimmed(raw);
    if (line.empty() || line.front() == '#') continue;
    if (!header_seen) {
      if (line != kTaughtPlanHeader)
        fail(line_number, "expected the header line \"" + std::string(kTaughtPlanHeader) + "\"");
      header_seen = true;
      continue;
    }
    if (samples.size() == control::kMaxTrajectorySamples) {
      fail(line_number, "more than " + std::to_string(control::kMaxTrajectorySamples) +
                            " samples; the firmware's plan table holds at most that many");
    }
    std::array<double, kTaughtPlanColumns> v{};
    std::string reason;
    if (!parse_row(line, v, reason)) fail(line_number, reason);
    control::TaughtSample s;
    s.time_s = v[0];
    s.theta_rad = {v[1], v[2], v[3]};
    s.theta_dot_rad_s = {v[4], v[5], v[6]};
    s.theta_ddot_rad_s2 = {v[7], v[8], v[9]};
    s.expected_force_on_tip_N = {v[10], v[11]};
    s.expected_soil_volume_m3 = v[12];
    s.expected_payload_kg = v[13];
    samples.push_back(s);
    lines.push_back(line_number);
  }
  if (in.bad()) throw SetupError(name + ": cannot read the taught plan");
  if (!header_seen) fail(line_number, "no header line \"" + std::string(kTaughtPlanHeader) + "\" (an empty plan)");

  auto plan = std::make_unique<control::DesiredTrajectory>();
  const control::TaughtPlanBuild build =
      control::build_taught_trajectory(config.nominal, samples, config.timing.sample_period_s, *plan);
  if (build.status != control::TaughtPlanStatus::ok) {
    const std::size_t at = build.failed_sample < lines.size() ? lines[build.failed_sample] : line_number;
    std::string reason = control::to_string(build.status);
    if (build.status == control::TaughtPlanStatus::joint_limit_violated) {
      reason += " (theta" + std::to_string(build.violated_joint + 2) + "; see [model.joint_limits])";
    } else if (build.status == control::TaughtPlanStatus::off_the_time_grid) {
      reason += " (timing.sample_period_s = " + std::to_string(config.timing.sample_period_s) + " s)";
    }
    fail(at, reason);
  }
  return plan;
}

std::unique_ptr<control::DesiredTrajectory> plan_stroke(const config::DigConfiguration& config,
                                                        config::Scenario scenario) {
  if (config.trajectory_choice.source == config::TrajectorySource::taught) {
    return load_taught_plan(config.trajectory_choice.taught_plan_file, config);
  }
  return planned_stroke(config, scenario);
}

}  // namespace excavator::program
