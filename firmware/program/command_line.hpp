#pragma once
/// A small, strict command-line parser shared by the project's programs: long options only,
/// `--name VALUE` or `--name=VALUE`, flags without a value, and a precise message for anything
/// it does not know. Start-up only (allocates).
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace excavator::program {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  /// `with_value`: options that take a value; `flags`: options that do not.
  CommandLine(int argc, char** argv, const std::set<std::string>& with_value, const std::set<std::string>& flags);

  [[nodiscard]] bool flag(const std::string& name) const { return flags_.count(name) != 0; }
  [[nodiscard]] std::optional<std::string> value(const std::string& name) const;
  [[nodiscard]] std::string value_or(const std::string& name, const std::string& fallback) const;
  /// The value parsed as a finite double; UsageError naming the option otherwise.
  [[nodiscard]] std::optional<double> number(const std::string& name) const;
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::set<std::string> flags_;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

}  // namespace excavator::program
