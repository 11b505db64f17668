#pragma once
/// The skeleton every program's main() stands on: one command-line parse, `--help` and
/// `--version` answered the same way everywhere, and one ladder from exceptions to exit codes.
///
/// Exit codes shared by every program (each program's --help lists its own on top of these):
///   0  done
///   2  bad usage or configuration: UsageError, config::ConfigError, SetupError
///   4  a file could not be read or written, or another run-time failure (std::exception)
///   5  the CAN interface cannot be opened (BusUnavailable)
/// Start-up and shut-down code only: allocates, does I/O.
#include <functional>
#include <set>
#include <string>

#include "firmware/program/command_line.hpp"

namespace excavator::program {

inline constexpr int kExitDone = 0;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitRuntime = 4;
inline constexpr int kExitBusUnavailable = 5;

struct ProgramInfo {
  const char* name;   ///< as the user types it, e.g. "excavator-sim"; prefixes every message
  const char* usage;  ///< the --help text, printed as it is
  std::set<std::string> options_with_value;
  std::set<std::string> flags;  ///< "help" and "version" are added
};

/// "NAME VERSION (git REVISION)": the project version and the revision it was built from.
[[nodiscard]] std::string version_line(const char* program_name);

/// Parses the command line, answers --help and --version, runs `body`, and turns what it
/// throws into a message on stderr ("NAME: …") and the exit codes above. Returns body's code.
[[nodiscard]] int run_program(const ProgramInfo& info, int argc, char** argv,
                              const std::function<int(const CommandLine&)>& body);

}  // namespace excavator::program
