// excavator-hil-report: merges what the controller and the plant logged during a run on the
// bus into the same trajectory.csv and summary.json as excavator-sim writes (plus the
// controller's `loop` statistics), and prints the table against the paper.
//
// Row k pairs the controller's record of plan sample k (what it commanded: tau_ff, the
// expected force, the expected bucket mass) with the plant's true state at that moment: in
// lockstep the plant subinterval with the same index as the controller's tick (the two run
// in step), in real time the last subinterval the plant had published when the command
// went out (both processes read the same CLOCK_MONOTONIC).
#include <filesystem>
#include <iostream>
#include <optional>

#include "firmware/config/config_file.hpp"
#include "firmware/control/desired_trajectory.hpp"
#include "firmware/program/controller_log_file.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/json_reader.hpp"
#include "firmware/program/json_writer.hpp"
#include "firmware/program/program_main.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "plant_sim/plant_log_file.hpp"
#include "tools/common/dig_report.hpp"
#include "tools/common/paper_reference.hpp"
#include "tools/hil/sensor_set_latency.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-hil-report --run DIR [--mode realtime|lockstep]
                            [--scenario homogeneous|bilayered|free] [--config FILE]
                            [--reduced-model] [--out DIR] [--check] [--quiet]

Builds DIR/trajectory.csv and DIR/summary.json (the keys of excavator-sim's, plus "loop",
"controller_machine", the processor the controller ran on, and "sensor_set_latency_us", the
age of the readings the commands were computed from: commands, p50, p99, max; null in lockstep)
from DIR/controller_samples.csv, DIR/controller.json and DIR/plant_steps.csv written by
excavator-controller --out DIR and excavator-plant --out DIR. Give the same --scenario,
--config and --reduced-model as the run had.

options:
  --run DIR         the run's folder (required)
  --mode MODE       the run's mode: realtime or lockstep (default: the one controller.json
                    records; another one is refused)
  --scenario NAME   the run's scenario: homogeneous, bilayered, free (default and check: the
                    same)
  --config FILE     the run's TOML overlay, if it had one
  --reduced-model   the controller ran without Coriolis/centripetal terms
  --out DIR         write there instead of into the run's folder
  --check           exit 1 unless every joint meets the paper's table
  --quiet           print nothing but errors
  --help            this text
  --version         the version and the git revision this program was built from

exit codes: 0 written; 1 --check and the paper's table is not met; 2 bad option or
            configuration, or a --mode or --scenario the run did not have; 4 a log is missing
            or malformed (the message names file, line and column), or the output cannot be
            written.
)";

// What the report takes from controller.json: the allocation count, the `loop` object and the
// machine (uname) the controller ran on, checked member by member so that a damaged file is
// named with the member that is wrong.
struct ControllerFigures {
  std::uint64_t heap_allocations_in_loop = 0;
  const excavator::program::JsonValue* loop = nullptr;
  std::string controller_machine;
};

ControllerFigures controller_figures(const excavator::program::JsonValue& controller) {
  ControllerFigures figures;
  figures.heap_allocations_in_loop = controller.member("heap_allocations_in_loop").as_uint64();
  figures.controller_machine = controller.member("controller_machine").as_string();
  const excavator::program::JsonValue& loop = controller.member("loop");
  for (const char* count : {"ticks", "subinterval_overruns", "sample_deadline_misses"}) loop.member(count).as_uint64();
  for (const char* histogram : {"wakeup_latency_us", "compute_us"}) {
    for (const char* figure : {"p50", "p99", "max"}) loop.member(histogram).member(figure).as_double();
  }
  figures.loop = &loop;
  return figures;
}

// The run's `name` ("mode", "scenario") as controller.json records it; the command line may
// repeat it but not contradict it (UsageError, exit 2).
std::string run_option(const excavator::program::CommandLine& cli, const std::string& name,
                       const excavator::program::JsonValue& controller, const std::filesystem::path& dir) {
  const std::string recorded = controller.member(name).as_string();
  if (const auto given = cli.value(name); given && *given != recorded) {
    throw excavator::program::UsageError("--" + name + " " + *given +
                                         " does not match the run: " + (dir / "controller.json").string() +
                                         " records " + name + " '" + recorded + "'");
  }
  return recorded;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{"excavator-hil-report",
                                  kUsage,
                                  {"run", "mode", "scenario", "config", "out"},
                                  {"reduced-model", "check", "quiet"}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    if (!cli.positional().empty()) throw program::UsageError("unexpected argument '" + cli.positional().front() + "'");
    const auto run_dir = cli.value("run");
    if (!run_dir) throw program::UsageError("--run DIR is required");
    // Checked before any file is read, so that a misspelt value is a usage error.
    (void)program::mode_option(cli);
    (void)program::scenario_option(cli);
    config::DigConfiguration cfg = config::load_dig_configuration(program::config_option(cli));
    if (cli.flag("reduced-model")) cfg.controller.reduced_model = true;

    const std::filesystem::path dir(*run_dir);
    const program::JsonValue controller_json = program::read_json_file(dir / "controller.json");
    const ControllerFigures figures = controller_figures(controller_json);
    // The run says how it ran: pairing its rows as another mode (lockstep by tick, real time by
    // clock) or against another scenario's plan would report errors of a run that never was.
    const std::string mode = run_option(cli, "mode", controller_json, dir);
    const std::string scenario_name = run_option(cli, "scenario", controller_json, dir);
    config::Scenario scenario = config::Scenario::homogeneous;
    if (!config::parse_scenario(scenario_name.c_str(), scenario) || (mode != "realtime" && mode != "lockstep")) {
      throw std::runtime_error((dir / "controller.json").string() + ": unknown mode '" + mode + "' or scenario '" +
                               scenario_name + "'");
    }

    const std::unique_ptr<control::DesiredTrajectory> plan = program::plan_stroke(cfg, scenario);
    const auto controller = program::read_controller_log(dir / "controller_samples.csv");
    const auto plant = plant::read_plant_log(dir / "plant_steps.csv");
    if (plant.empty()) throw std::runtime_error((dir / "plant_steps.csv").string() + ": no subinterval logged");

    const std::size_t n = plan->samples();
    std::vector<tools::SampleRecord> rows;
    std::size_t plant_index = 0;
    for (const app::ControllerSampleRecord& c : controller) {
      if (c.plan_sample < 0 || c.plan_sample >= static_cast<std::int64_t>(n)) continue;
      const plant::PlantStepRecord* truth = nullptr;
      if (mode == "lockstep") {
        // Indexed only after the bounds check, so the narrowing to std::size_t (32-bit on armhf) is exact.
        if (c.tick < plant.size() && plant[static_cast<std::size_t>(c.tick)].step == c.tick) {
          truth = &plant[static_cast<std::size_t>(c.tick)];
        }
      } else {
        while (plant_index + 1 < plant.size() && plant[plant_index + 1].time_ns <= c.time_ns) ++plant_index;
        if (plant[plant_index].time_ns <= c.time_ns) truth = &plant[plant_index];
      }
      if (truth == nullptr) {
        throw std::runtime_error("no plant subinterval matches controller sample " + std::to_string(c.plan_sample) +
                                 " (tick " + std::to_string(c.tick) + ")");
      }
      const control::TrajectorySample& d = plan->at(static_cast<std::size_t>(c.plan_sample));
      rows.push_back(tools::sample_record(d, c.output, *truth, cfg.nominal.bucket.mass_kg));
    }
    if (rows.size() != n) {
      throw std::runtime_error("the controller logged " + std::to_string(rows.size()) + " of the plan's " +
                               std::to_string(n) + " samples (the dig did not finish; see controller.json)");
    }

    tools::DigSummary s;
    s.scenario = config::to_string(scenario);
    s.sample_period_s = cfg.timing.sample_period_s;
    s.subinterval_s = cfg.timing.subinterval_s;
    s.reduced_model = cfg.controller.reduced_model;
    s.paper_error_norm_over_n_rad = tools::paper_error_norm_over_n_rad(scenario);
    tools::summarise_errors(rows, s);
    s.soil_volume_m3 = rows.back().soil_volume_m3;
    s.heap_allocations_in_loop = figures.heap_allocations_in_loop;

    const std::filesystem::path out = cli.value_or("out", dir.string());
    std::filesystem::create_directories(out);
    tools::write_trajectory_csv(out, rows);
    // In real time both logs are on the machine's CLOCK_MONOTONIC; a lockstep run's plant log is
    // on machine time, so there is no latency to speak of there.
    const std::optional<tools::SensorSetLatency> latency =
        mode == "realtime" ? std::optional(tools::sensor_set_latency(controller, plant)) : std::nullopt;
    tools::write_summary_json(out, s, [&figures, &latency](program::JsonWriter& json) {
      json.key("loop");
      program::write_json_value(json, *figures.loop);
      json.key("controller_machine").string(figures.controller_machine);
      json.key("sensor_set_latency_us");
      if (latency) {
        json.begin_object();
        json.key("commands").integer(latency->commands);
        json.key("p50").number(latency->p50_us, 6);
        json.key("p99").number(latency->p99_us, 6);
        json.key("max").number(latency->max_us, 6);
        json.end_object();
      } else {
        json.null();
      }
    });
    if (!cli.flag("quiet")) tools::print_error_table(std::cout, s);
    if (cli.flag("check") && !tools::meets_paper_table(s)) return 1;
    return 0;
  });
}
