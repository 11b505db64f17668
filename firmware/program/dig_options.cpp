#include "firmware/program/dig_options.hpp"

namespace excavator::program {

config::Scenario scenario_option(const CommandLine& cli) {
  config::Scenario scenario = config::Scenario::homogeneous;
  const std::string name = cli.value_or("scenario", "homogeneous");
  if (!config::parse_scenario(name.c_str(), scenario)) {
    throw UsageError("--scenario must be homogeneous, bilayered or free (got '" + name + "')");
  }
  return scenario;
}

std::optional<std::filesystem::path> config_option(const CommandLine& cli) {
  if (const auto c = cli.value("config")) return std::filesystem::path(*c);
  return std::nullopt;
}

std::string mode_option(const CommandLine& cli) {
  const std::string mode = cli.value_or("mode", "realtime");
  if (mode != "realtime" && mode != "lockstep") {
    throw UsageError("--mode must be realtime or lockstep (got '" + mode + "')");
  }
  return mode;
}

BusProgramOptions bus_program_options(const CommandLine& cli) {
  if (!cli.positional().empty()) throw UsageError("unexpected argument '" + cli.positional().front() + "'");
  BusProgramOptions o;
  o.mode = mode_option(cli);
  o.scenario = scenario_option(cli);
  o.config_file = config_option(cli);
  o.iface = cli.value_or("can", "vcan0");
  if (const auto p = cli.number("fifo-priority")) {
    if (*p < 1 || *p > 99 || *p != static_cast<double>(static_cast<int>(*p))) {
      throw UsageError("--fifo-priority must be a whole number 1..99");
    }
    o.fifo_priority = static_cast<int>(*p);
  }
  return o;
}

}  // namespace excavator::program
