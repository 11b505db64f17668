// excavator-sim: the paper's digging experiment in one process (controller + simulated plant).
#include <filesystem>
#include <iostream>

#include "firmware/config/config_file.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/program_main.hpp"
#include "tools/common/dig_report.hpp"
#include "tools/excavator_sim/simulation.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-sim [--scenario homogeneous|bilayered|free] [--config FILE]
                     [--reduced-model] [--out DIR] [--check] [--quiet]

Runs one digging stroke of the Andrade-Cetto & Koivo experiment in one process: the firmware's
computed-torque + PD position-force controller (every 0.01 s sample) against the simulated
excavator and soil (RK4 every 0.001 s subinterval), and prints ||e_i||2/N beside the paper's.

options:
  --scenario NAME   homogeneous (default), bilayered (a stiffer layer 0.20 m down), free (no soil)
  --config FILE     TOML overlaid on the built-in config/default.toml (give only what you change)
  --reduced-model   controller model without Coriolis/centripetal terms (the paper's C = 0 variant)
  --out DIR         write DIR/summary.json and DIR/trajectory.csv (DIR is created); plot them
                    with tools/plot DIR
  --check           exit 1 unless every joint meets the paper's table
  --quiet           print nothing but errors
  --help            this text
  --version         the version and the git revision this program was built from

exit codes: 0 done; 1 --check and the table is not met; 2 bad option or configuration (also one
            that cannot be run, e.g. an unreachable path); 4 output not written.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{
      "excavator-sim", kUsage, {"scenario", "config", "out"}, {"reduced-model", "check", "quiet"}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    if (!cli.positional().empty()) throw program::UsageError("unexpected argument '" + cli.positional().front() + "'");
    const config::Scenario scenario = program::scenario_option(cli);
    config::DigConfiguration cfg = config::load_dig_configuration(program::config_option(cli));
    if (cli.flag("reduced-model")) cfg.controller.reduced_model = true;

    const tools::SimulationRun run = tools::run_simulation(cfg, scenario);
    if (const auto out = cli.value("out")) {
      std::filesystem::create_directories(*out);
      tools::write_trajectory_csv(*out, run.rows);
      tools::write_summary_json(*out, run.summary);
    }
    if (!cli.flag("quiet")) {
      tools::print_error_table(std::cout, run.summary);
      if (run.saturated_commands > 0 || run.end_stop_hits > 0 || run.fault_samples > 0 || run.unencodable_frames > 0) {
        std::cout << "  warning: " << run.saturated_commands << " saturated commands, " << run.end_stop_hits
                  << " end-stop subintervals, " << run.fault_samples << " faulted samples, " << run.unencodable_frames
                  << " values the bus cannot carry\n";
      }
    }
    if (cli.flag("check") && !run.summary.paper_error_norm_over_n_rad) {
      // The paper has no table for free motion: nothing to check, which is not a failure.
      if (!cli.flag("quiet")) std::cout << "  --check: the paper has no table for this scenario\n";
      return 0;
    }
    if (cli.flag("check") && !tools::meets_paper_table(run.summary)) return 1;
    return 0;
  });
}
