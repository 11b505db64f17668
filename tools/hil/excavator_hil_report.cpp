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
#include <fstream>
#include <iostream>
#include <sstream>

#include "firmware/control/desired_trajectory.hpp"
#include "firmware/program/program_main.hpp"
#include "firmware/config/config_file.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "tools/common/dig_report.hpp"
#include "tools/common/paper_reference.hpp"
#include "firmware/program/controller_log_file.hpp"
#include "firmware/program/json_writer.hpp"
#include "firmware/program/loop_statistics_json.hpp"
#include "plant_sim/plant_log_file.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-hil-report --run DIR [--mode realtime|lockstep]
                            [--scenario homogeneous|bilayered|free] [--config FILE]
                            [--reduced-model] [--out DIR] [--check] [--quiet]

Builds DIR/trajectory.csv and DIR/summary.json (the keys of excavator-sim's, plus "loop")
from DIR/controller_samples.csv, DIR/controller.json and DIR/plant_steps.csv written by
excavator-controller --out DIR and excavator-plant --out DIR. Give the same --scenario,
--config and --reduced-model as the run had.

options:
  --run DIR         the run's folder (required)
  --mode MODE       the run's mode: realtime (default) or lockstep
  --scenario NAME   the run's scenario: homogeneous (default), bilayered, free
  --config FILE     the run's TOML overlay, if it had one
  --reduced-model   the controller ran without Coriolis/centripetal terms
  --out DIR         write there instead of into the run's folder
  --check           exit 1 unless every joint meets the paper's table
  --quiet           print nothing but errors
  --help            this text
  --version         the version and the git revision this program was built from

exit codes: 0 written; 1 --check and the paper's table is not met; 2 bad option or
            configuration; 4 a log is missing or malformed, or the output cannot be written.
)";

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The two JSON files are our own, one member per line; this reads what the report needs
// from them without a JSON library.
std::string json_member_text(const std::string& json, const std::string& key, const std::filesystem::path& file) {
  const std::string quoted = "\"" + key + "\": ";
  const std::size_t at = json.find(quoted);
  if (at == std::string::npos) throw std::runtime_error(file.string() + ": no member \"" + key + "\"");
  std::size_t begin = at + quoted.size();
  std::size_t end = begin;
  if (json[begin] == '{') {
    int depth = 0;
    for (; end < json.size(); ++end) {
      if (json[end] == '{') ++depth;
      if (json[end] == '}' && --depth == 0) break;
    }
    return json.substr(begin, end + 1 - begin);
  }
  end = json.find_first_of(",\n}", begin);
  return json.substr(begin, end - begin);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{"excavator-hil-report", kUsage, {"run", "mode", "scenario", "config", "out"}, {"reduced-model", "check", "quiet"}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    if (!cli.positional().empty()) throw program::UsageError("unexpected argument '" + cli.positional().front() + "'");
    const auto run_dir = cli.value("run");
    if (!run_dir) throw program::UsageError("--run DIR is required");
    const std::string mode = program::mode_option(cli);
    const config::Scenario scenario = program::scenario_option(cli);
    config::DigConfiguration cfg = config::load_dig_configuration(program::config_option(cli));
    if (cli.flag("reduced-model")) cfg.controller.reduced_model = true;

    const std::unique_ptr<control::DesiredTrajectory> plan = program::plan_stroke(cfg, scenario);

    const std::filesystem::path dir(*run_dir);
    const auto controller = program::read_controller_log(dir / "controller_samples.csv");
    const auto plant = plant::read_plant_log(dir / "plant_steps.csv");
    const std::string controller_json = read_text(dir / "controller.json");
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
      tools::SampleRecord r;
      r.t_s = d.time_s;
      r.theta_d_rad = d.theta_rad;
      r.dtheta_d_rad_s = d.theta_dot_rad_s;
      r.ddtheta_d_rad_s2 = d.theta_ddot_rad_s2;
      r.theta_rad = truth->state.theta_rad;
      r.dtheta_rad_s = truth->state.theta_dot_rad_s;
      r.tip_d_m = d.tip_m;
      r.tip_m = truth->tip_m;
      r.ft_N = truth->soil.tangential_N;
      r.fn_N = truth->soil.normal_N;
      r.force_N = truth->soil.force_on_tip_N;
      r.force_d_N = c.output.expected_force_on_tip_N;
      r.tau_ff_Nm = c.output.feedforward_torque_Nm;
      r.tau_Nm = truth->applied_torque_Nm;
      r.cylinder_force_N = truth->applied_force_N;
      r.soil_volume_m3 = truth->soil_volume_m3;
      r.bucket_mass_kg = truth->bucket_mass_kg;
      r.bucket_mass_d_kg = cfg.nominal.bucket.mass_kg + d.expected_payload_kg;
      rows.push_back(r);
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
    s.heap_allocations_in_loop = std::stoull(json_member_text(controller_json, "heap_allocations_in_loop", dir));
    const std::string loop = json_member_text(controller_json, "loop", dir / "controller.json");

    const std::filesystem::path out = cli.value_or("out", dir.string());
    std::filesystem::create_directories(out);
    tools::write_trajectory_csv(out, rows);
    tools::write_summary_json(out, s, "\"loop\": " + loop);
    if (!cli.flag("quiet")) tools::print_error_table(std::cout, s);
    if (cli.flag("check") && !tools::meets_paper_table(s)) return 1;
    return 0;
  });
}
