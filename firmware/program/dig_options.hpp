#pragma once
/// The command-line options every dig program shares (excavator-sim, excavator-controller,
/// excavator-plant, excavator-hil-report): one parser, one wording of every error.
#include <filesystem>
#include <optional>
#include <string>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/program/command_line.hpp"

namespace excavator::program {

/// --scenario homogeneous|bilayered|free (default homogeneous); UsageError otherwise.
[[nodiscard]] config::Scenario scenario_option(const CommandLine& cli);
/// --config FILE, if given.
[[nodiscard]] std::optional<std::filesystem::path> config_option(const CommandLine& cli);

/// The options of the two bus programs.
struct BusProgramOptions {
  std::string mode;  ///< "realtime" or "lockstep"
  config::Scenario scenario = config::Scenario::homogeneous;
  std::optional<std::filesystem::path> config_file;
  std::string iface;  ///< --can, default vcan0
  int fifo_priority = 0;
};
[[nodiscard]] BusProgramOptions bus_program_options(const CommandLine& cli);

/// --mode realtime|lockstep (default realtime); UsageError otherwise.
[[nodiscard]] std::string mode_option(const CommandLine& cli);

}  // namespace excavator::program
