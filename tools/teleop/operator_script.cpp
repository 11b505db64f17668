#include "tools/teleop/operator_script.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <system_error>

namespace excavator::teleop {

namespace {

constexpr const char* kHeader = "t_s,boom,arm,bucket";
// Rows are compared with the loop's sample times k · T, which carry rounding: a row takes
// effect at the first sample within this much of its time.
constexpr double kTimeTolerance_s = 1e-9;
constexpr std::size_t kMaxLineLength = 1024;

std::string trimmed(const std::string& line) {
  const std::size_t begin = line.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return {};
  const std::size_t end = line.find_last_not_of(" \t\r");
  return line.substr(begin, end - begin + 1);
}

// Four comma-separated numbers; false and the reason otherwise.
bool parse_fields(const std::string& line, std::array<double, 4>& out, std::string& reason) {
  std::size_t begin = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const std::size_t comma = line.find(',', begin);
    if (i < 3 && comma == std::string::npos) {
      reason = std::to_string(i + 1) + " field(s), expected 4 (t_s,boom,arm,bucket)";
      return false;
    }
    if (i == 3 && comma != std::string::npos) {
      reason = "more than 4 fields, expected 4 (t_s,boom,arm,bucket)";
      return false;
    }
    const std::string field = trimmed(line.substr(begin, (comma == std::string::npos ? line.size() : comma) - begin));
    const char* from = field.data();
    const char* to = field.data() + field.size();
    if (from < to && *from == '+') ++from;
    double v = 0.0;
    const auto [ptr, error] = std::from_chars(from, to, v);
    if (field.empty() || error != std::errc() || ptr != to || !std::isfinite(v)) {
      static constexpr std::array<const char*, 4> kNames{"t_s", "boom", "arm", "bucket"};
      reason = std::string(kNames[i]) + " ('" + field + "') is not a finite number";
      return false;
    }
    out[i] = v;
    begin = comma + 1;
  }
  return true;
}

}  // namespace

OperatorScript OperatorScript::parse(std::istream& in, const std::string& source) {
  const auto fail = [&source](std::size_t line, const std::string& reason) {
    throw OperatorScriptError(source + ":" + std::to_string(line) + ": " + reason);
  };
  OperatorScript script;
  std::string raw;
  std::size_t line_number = 0;
  bool header_seen = false;
  while (std::getline(in, raw)) {
    ++line_number;
    if (raw.size() > kMaxLineLength) fail(line_number, "line longer than 1024 characters");
    const std::string line = trimmed(raw);
    if (line.empty() || line.front() == '#') continue;
    if (!header_seen) {
      if (line != kHeader) fail(line_number, std::string("expected the header line \"") + kHeader + "\"");
      header_seen = true;
      continue;
    }
    std::array<double, 4> v{};
    std::string reason;
    if (!parse_fields(line, v, reason)) fail(line_number, reason);
    OperatorScriptRow row;
    row.time_s = v[0];
    row.deflection = {v[1], v[2], v[3]};
    static constexpr std::array<const char*, 3> kJoints{"boom", "arm", "bucket"};
    for (int j = 0; j < 3; ++j) {
      if (std::abs(row.deflection(j)) > 1.0) {
        fail(line_number, std::string(kJoints[static_cast<std::size_t>(j)]) + " deflection " +
                              std::to_string(row.deflection(j)) + " is outside [-1, 1]");
      }
    }
    if (script.rows_.empty() && row.time_s != 0.0) fail(line_number, "the first row must be at t_s = 0");
    if (!script.rows_.empty() && !(row.time_s > script.rows_.back().time_s)) {
      fail(line_number, "t_s " + std::to_string(row.time_s) + " is not after the previous row's " +
                            std::to_string(script.rows_.back().time_s));
    }
    if (row.time_s > kMaxOperatorScript_s) {
      fail(line_number, "t_s " + std::to_string(row.time_s) +
                            " is beyond the longest script, 20 s (the taught plan "
                            "must fit the firmware's plan table)");
    }
    script.rows_.push_back(row);
  }
  if (in.bad()) throw OperatorScriptError(source + ": cannot read the operator script");
  if (!header_seen) fail(line_number, std::string("no header line \"") + kHeader + "\"");
  if (script.rows_.size() < 2) fail(line_number, "a script needs at least two rows (the last one ends it)");
  if (!script.rows_.back().deflection.isZero(0.0)) {
    fail(line_number, "the last row ends the script: its deflections must be 0,0,0");
  }
  return script;
}

OperatorScript OperatorScript::read_file(const std::filesystem::path& file) {
  std::error_code error;
  if (std::filesystem::status(file, error).type() != std::filesystem::file_type::regular) {
    throw OperatorScriptError(file.string() + ": cannot read the operator script (" +
                              (error ? error.message() : std::string("not a regular file")) + ")");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw OperatorScriptError(file.string() + ": cannot open the operator script");
  return parse(in, file.string());
}

model::JointVector OperatorScript::deflection_at(double t_s) const {
  if (t_s < -kTimeTolerance_s || t_s >= duration_s() - kTimeTolerance_s) return model::JointVector::Zero();
  if (cursor_ >= rows_.size() || rows_[cursor_].time_s > t_s + kTimeTolerance_s) cursor_ = 0;  // asked backwards
  while (cursor_ + 1 < rows_.size() && rows_[cursor_ + 1].time_s <= t_s + kTimeTolerance_s) ++cursor_;
  return rows_[cursor_].deflection;
}

}  // namespace excavator::teleop
