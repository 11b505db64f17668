#include "firmware/program/program_main.hpp"

#include <exception>
#include <iostream>

#include "firmware/config/config_file.hpp"
#include "firmware/program/build_version.hpp"
#include "firmware/program/bus_setup.hpp"
#include "firmware/program/stroke_plan.hpp"

namespace excavator::program {

std::string version_line(const char* program_name) {
  return std::string(program_name) + " " + std::string(kProjectVersion) + " (git " + std::string(kGitRevision) + ")";
}

int run_program(const ProgramInfo& info, int argc, char** argv, const std::function<int(const CommandLine&)>& body) {
  std::set<std::string> flags = info.flags;
  flags.insert("help");
  flags.insert("version");
  try {
    const CommandLine cli(argc, argv, info.options_with_value, flags);
    if (cli.flag("help")) {
      std::cout << info.usage;
      return kExitDone;
    }
    if (cli.flag("version")) {
      std::cout << version_line(info.name) << '\n';
      return kExitDone;
    }
    return body(cli);
  } catch (const UsageError& e) {
    std::cerr << info.name << ": " << e.what() << "\n(see " << info.name << " --help)\n";
    return kExitUsage;
  } catch (const config::ConfigError& e) {
    std::cerr << info.name << ": configuration error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const SetupError& e) {
    std::cerr << info.name << ": " << e.what() << '\n';
    return kExitUsage;
  } catch (const BusUnavailable& e) {
    std::cerr << info.name << ": " << e.what() << '\n';
    return kExitBusUnavailable;
  } catch (const std::exception& e) {
    std::cerr << info.name << ": " << e.what() << '\n';
    return kExitRuntime;
  }
}

}  // namespace excavator::program
