// excavator-teach: the taught plan from a teach run's bus log alone (docs/TEACH_AND_REPEAT.md):
// the encoders' joint path, smoothed and differentiated every control period, and the measured
// bucket forces, as the plan file trajectory.source = "taught" loads.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>

#include "firmware/config/config_file.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/json_writer.hpp"
#include "firmware/program/program_main.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "tools/teleop/taught_plan.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-teach LOG --out PLAN [--config FILE] [--scenario NAME]
                       [--half-window-s H] [--summary FILE]

Turns the bus log of a teach (excavator-teleop against excavator-plant, recorded in the candump
log format) into a taught plan for the controller: the joint path of the EncoderBoomArm and
EncoderBucket frames and the forces of the BucketForce frames, from the first ControllerStatus
`dig` to the first `finished`. theta_d, its rate and acceleration every timing.sample_period_s
come from a least-squares quadratic fitted to the 1-ms readings within +-H of each sample; the
expected force is the mean sensor force within half a sample, in the base frame. Repeat it
with trajectory.source = "taught" and trajectory.taught_plan_file = PLAN (docs/TEACH_AND_REPEAT.md).

options:
  --out PLAN          the plan file to write (CSV; checked by loading it back as the firmware does)
  --config FILE       TOML overlaid on the built-in config/default.toml (the nominal model, the
                      control period, the expected soil): the teach's configuration
  --scenario NAME     the soil the controller expects along the plan: homogeneous (default),
                      bilayered, free
  --half-window-s H   half width of the smoothing fit, 0.003..0.2 s (default 0.02)
  --summary FILE      also write a JSON summary: samples, duration_s, the tip's start, deepest
                      point and reach, the largest measured force, frames read and refused
  --help              this text
  --version           the version and the git revision this program was built from

exit codes: 0 plan written; 2 bad usage or configuration, a malformed line in LOG (LOG:LINE:
            column C: reason), a log with no dig, or a plan the firmware would refuse;
            4 LOG cannot be read or PLAN cannot be written.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{
      "excavator-teach", kUsage, {"out", "config", "scenario", "half-window-s", "summary"}, {}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    if (cli.positional().size() != 1) throw program::UsageError("give exactly one LOG");
    const std::string log_path = cli.positional().front();
    const auto out = cli.value("out");
    if (!out) throw program::UsageError("--out PLAN is required");
    const config::Scenario scenario = program::scenario_option(cli);
    const auto config_value = cli.value("config");
    const config::DigConfiguration cfg = config::load_dig_configuration(
        config_value ? std::optional<std::filesystem::path>(*config_value) : std::nullopt);
    teleop::TeachSettings settings;
    settings.sample_period_s = cfg.timing.sample_period_s;
    if (const auto h = cli.number("half-window-s")) {
      if (!(*h >= 0.003 && *h <= 0.2)) throw program::UsageError("--half-window-s must lie in [0.003, 0.2] s");
      settings.half_window_s = *h;
    }

    std::ifstream in(log_path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + log_path);
    trace::TraceReader reader(in, log_path);
    teleop::TeachRecording recording;
    std::vector<control::TaughtSample> samples;
    try {
      recording = teleop::read_teach_recording(reader, cfg.nominal);
      samples = teleop::taught_samples(recording, cfg, scenario, settings);
    } catch (const trace::TraceInputError& e) {
      throw program::SetupError(e.what());
    } catch (const teleop::TeachLogError& e) {
      throw program::SetupError(log_path + ": " + e.what());
    }
    teleop::write_taught_plan(*out, samples);
    // The file as the firmware will read it: a plan it would refuse fails here, not at the repeat.
    const std::unique_ptr<control::DesiredTrajectory> plan = program::load_taught_plan(*out, cfg);

    model::PlaneVector deepest = plan->at(0).tip_m;
    double reach_min_m = std::numeric_limits<double>::infinity();
    double reach_max_m = -reach_min_m;
    double peak_force_N = 0.0;
    for (std::size_t k = 0; k <= plan->samples(); ++k) {
      const control::TrajectorySample& s = plan->at(k);
      if (s.tip_m.y() < deepest.y()) deepest = s.tip_m;
      reach_min_m = std::min(reach_min_m, s.tip_m.x());
      reach_max_m = std::max(reach_max_m, s.tip_m.x());
      peak_force_N = std::max(peak_force_N, s.expected_force_on_tip_N.norm());
    }
    const double duration_s = static_cast<double>(plan->samples()) * cfg.timing.sample_period_s;
    std::cout << "excavator-teach: " << samples.size() << " samples (" << duration_s << " s) from "
              << recording.encoders.size() << " encoder readings; tip from (" << plan->at(0).tip_m.x() << ", "
              << plan->at(0).tip_m.y() << ") m, deepest z " << deepest.y() << " m, reach x " << reach_min_m << ".."
              << reach_max_m << " m, largest force " << peak_force_N << " N; " << recording.unusable_frames
              << " frames refused (CRC, length or range)\n";
    if (const auto summary = cli.value("summary")) {
      program::JsonWriter json;
      json.begin_object();
      json.key("log").string(log_path);
      json.key("plan").string(*out);
      json.key("samples").integer(samples.size());
      json.key("duration_s").number(duration_s);
      json.key("half_window_s").number(settings.half_window_s);
      json.key("frames").integer(recording.frames);
      json.key("frames_refused").integer(recording.unusable_frames);
      json.key("encoder_readings").integer(recording.encoders.size());
      json.key("force_readings").integer(recording.forces.size());
      json.key("tip_start_m").begin_array().number(plan->at(0).tip_m.x()).number(plan->at(0).tip_m.y()).end_array();
      json.key("tip_end_m")
          .begin_array()
          .number(plan->at(plan->samples()).tip_m.x())
          .number(plan->at(plan->samples()).tip_m.y())
          .end_array();
      json.key("deepest_tip_m").begin_array().number(deepest.x()).number(deepest.y()).end_array();
      json.key("reach_min_x_m").number(reach_min_m);
      json.key("reach_max_x_m").number(reach_max_m);
      json.key("largest_expected_force_N").number(peak_force_N);
      json.end_object();
      program::write_json_file(*summary, json);
    }
    return 0;
  });
}
