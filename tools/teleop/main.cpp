// excavator-teleop: an operator digs through the operator assist, on the CAN bus, in place of
// excavator-controller and against the unchanged excavator-plant: the teach half of teach and
// repeat (docs/TEACH_AND_REPEAT.md). The loop and the link are the controller's
// (firmware/app/control_loop, hal/link/controller_link); the assist is firmware/control's.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/control_loop.hpp"
#include "firmware/config/config_file.hpp"
#include "firmware/control/operator_assist.hpp"
#include "firmware/program/bus_setup.hpp"
#include "firmware/program/controller_assembly.hpp"
#include "firmware/program/csv_file.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/dig_rehearsal.hpp"
#include "firmware/program/json_writer.hpp"
#include "firmware/program/link_counters_json.hpp"
#include "firmware/program/loop_statistics_json.hpp"
#include "firmware/program/program_main.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "hal/link/controller_link.hpp"
#include "hal/os/monotonic_clock.hpp"
#include "hal/os/realtime_process.hpp"
#include "hal/os/stop_signal.hpp"
#include "plant_sim/plant_node_settings.hpp"
#include "tools/teleop/keyboard_joystick.hpp"
#include "tools/teleop/operator_script.hpp"
#include "tools/teleop/teleop_app.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-teleop (--operator FILE | --keyboard [--record-script FILE])
                        [--check] [--can IFACE] [--mode realtime|lockstep]
                        [--scenario homogeneous|bilayered|free] [--config FILE]
                        [--out DIR] [--fifo-priority N] [--quiet]

An operator digs through the operator assist of an electro-hydraulic machine, over the CAN bus,
in place of excavator-controller and against excavator-plant: each joystick deflection in
[-1, 1] asks for a joint rate (teleop.max_rate_rad_s), integrated into a joint reference that
starts at the machine's pose; a PD on that reference plus the nominal model's gravity torque
gives the joint torques, sent as cylinder forces. It speaks the controller's protocol: status
boot -> wait_for_plant -> hold -> dig (the operator) -> done -> finished, and ends when the
plant answers locked (docs/TEACH_AND_REPEAT.md, docs/RUNTIME.md).

options:
  --operator FILE     a scripted joystick: CSV "t_s,boom,arm,bucket", deflections in [-1, 1]
                      held from their row's time to the next; the first row at 0, the last row
                      (zeros) ends the dig; at most 20 s (docs/TEACH_AND_REPEAT.md)
  --keyboard          the keyboard of this terminal (/dev/tty) as latching levers, in real time
                      only: w/s boom +/-, e/d arm +/-, r/f bucket +/- (a quarter of the travel
                      per press), space centres all, q or Enter ends the dig
  --record-script F   with --keyboard: write what was done as an operator script to F, which
                      --operator F plays again
  --can IFACE         CAN interface (default vcan0); without kernel CAN, run under tools/vcan-sandbox
  --mode MODE         realtime (default) or lockstep (SYNC per subinterval), as excavator-controller
  --scenario NAME     the plant's scenario; here it only sizes the check of the plant's run length
  --config FILE       TOML overlaid on the built-in config/default.toml ([teleop], [timing], [runtime])
  --out DIR           write DIR/teleop_samples.csv (one row per 0.01 s sample) and DIR/teleop.json
  --fifo-priority N   request SCHED_FIFO priority N (1..99); refused -> warning, not failure
  --quiet             print nothing but warnings and errors
  --check             check the operator script and the configuration (exit 0 or 2), then end
                      without opening the bus
  --help              this text
  --version           the version and the git revision this program was built from

exit codes: 0 the dig was done and handed over to the plant's locked valves; 2 bad option,
            configuration or operator script (the message says FILE:LINE: reason); 3 the teach
            ended in safe hold (a fault); 4 output not written, or the terminal cannot be used;
            5 the CAN interface cannot be opened; 6 stopped by SIGTERM or SIGINT.
)";

constexpr const char* kSamplesHeader =
    "sample,teach_time_s,state,deflection_boom,deflection_arm,deflection_bucket,theta2_ref_rad,theta3_ref_rad,"
    "theta4_ref_rad,theta2_ref_dot_rad_s,theta3_ref_dot_rad_s,theta4_ref_dot_rad_s,theta2_rad,theta3_rad,theta4_rad,"
    "theta2_dot_rad_s,theta3_dot_rad_s,theta4_dot_rad_s,force_tangential_N,force_normal_N,torque2_Nm,torque3_Nm,"
    "torque4_Nm,command_boom_N,command_arm_N,command_bucket_N,saturated_cylinders";

void write_samples(const std::filesystem::path& file, const excavator::teleop::TeleopLog& log) {
  excavator::program::CsvWriter csv(file);
  csv.header(kSamplesHeader);
  for (const excavator::teleop::TeleopSampleRecord& r : log.records()) {
    csv.value(static_cast<double>(r.sample));
    csv.value(r.teach_time_s);
    csv.value(static_cast<double>(r.state));
    for (int j = 0; j < 3; ++j) csv.value(r.deflection(j));
    for (int j = 0; j < 3; ++j) csv.value(r.output.reference_rad(j));
    for (int j = 0; j < 3; ++j) csv.value(r.output.reference_rate_rad_s(j));
    for (int j = 0; j < 3; ++j) csv.value(r.measured.theta_rad(j));
    for (int j = 0; j < 3; ++j) csv.value(r.measured.theta_dot_rad_s(j));
    csv.value(r.measured.bucket_force.tangential_N);
    csv.value(r.measured.bucket_force.normal_N);
    for (int j = 0; j < 3; ++j) csv.value(r.output.torque_Nm(j));
    for (int j = 0; j < 3; ++j) csv.value(r.output.command_N(j));
    csv.value(static_cast<double>(r.output.saturated_cylinders));
    csv.end_row();
  }
  csv.close();
}

/// The keyboard teach as an operator script: a row wherever a lever moved, and the end row.
void write_script(const std::filesystem::path& file, const excavator::teleop::TeleopLog& log) {
  std::ofstream out(file);
  out << "# recorded by excavator-teleop --keyboard\nt_s,boom,arm,bucket\n";
  excavator::model::JointVector last = excavator::model::JointVector::Constant(2.0);  // no lever is there
  double end_s = 0.0;
  for (const excavator::teleop::TeleopSampleRecord& r : log.records()) {
    if (r.state != hal::io::ControllerState::dig) continue;
    end_s = r.teach_time_s + 0.01;
    if (r.deflection == last) continue;
    last = r.deflection;
    out << r.teach_time_s << ',' << r.deflection(0) << ',' << r.deflection(1) << ',' << r.deflection(2) << '\n';
  }
  out << end_s << ",0,0,0\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

/// The teleop's application on scratch state: the whole teach against a machine that stands
/// still at `pose_rad`, so that every code path of the assist and the app has run once.
void rehearse_teleop(const excavator::config::DigConfiguration& cfg, const excavator::model::JointVector& pose_rad,
                     excavator::teleop::DeflectionSource& input, std::uint64_t samples) {
  using namespace excavator;
  control::OperatorAssistSettings settings;
  settings.max_rate_rad_s = cfg.teleop.max_rate_rad_s;
  settings.natural_frequency_rad_s = cfg.teleop.natural_frequency_rad_s;
  settings.damping_ratio = cfg.teleop.damping_ratio;
  settings.sample_period_s = cfg.timing.sample_period_s;
  settings.subinterval_s = cfg.timing.subinterval_s;
  control::OperatorAssist assist(cfg.nominal, settings);
  std::vector<teleop::TeleopSampleRecord> storage(static_cast<std::size_t>(samples));
  teleop::TeleopLog log(storage);
  teleop::TeleopApp app(assist, input, log, cfg);
  hal::io::SensorSnapshot sensors;
  sensors.complete = true;
  sensors.ever_complete = true;
  sensors.plant_status_seen = true;
  sensors.plant_state = hal::io::PlantState::running;
  sensors.reading.theta_rad = pose_rad;
  const auto subinterval_ns = static_cast<std::int64_t>(std::llround(cfg.timing.subinterval_s * 1e9));
  app.start();
  const std::uint64_t ticks = samples * static_cast<std::uint64_t>(cfg.timing.subintervals_per_sample());
  for (std::uint64_t tick = 0; tick < ticks && !app.finished(); ++tick) {
    sensors.reading.source_tick = static_cast<std::int64_t>(tick);
    if (app.state() == hal::io::ControllerState::finished) sensors.plant_state = hal::io::PlantState::locked;
    const app::TickActions actions =
        app.on_tick(tick, sensors, static_cast<std::int64_t>(tick) * subinterval_ns, false);
    if (actions.sample_tick) app.on_command_sent(static_cast<std::int64_t>(tick) * subinterval_ns);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{
      "excavator-teleop",
      kUsage,
      {"can", "mode", "scenario", "config", "out", "fifo-priority", "operator", "record-script"},
      {"keyboard", "quiet", "check"}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    const program::BusProgramOptions options = program::bus_program_options(cli);
    const config::DigConfiguration cfg = config::load_dig_configuration(options.config_file);
    const bool quiet = cli.flag("quiet");
    const bool keyboard = cli.flag("keyboard");
    const auto operator_file = cli.value("operator");
    if (keyboard == operator_file.has_value()) {
      throw program::UsageError("give exactly one of --operator FILE and --keyboard");
    }
    if (cli.value("record-script") && !keyboard) throw program::UsageError("--record-script needs --keyboard");
    if (keyboard && options.mode != "realtime") {
      throw program::UsageError("--keyboard needs --mode realtime (lockstep runs on the plant's time, not yours)");
    }

    // --- initialisation: everything that allocates happens here -------------------------
    std::optional<teleop::OperatorScript> script;
    double longest_dig_s = teleop::kMaxOperatorScript_s;
    if (operator_file) {
      try {
        script = teleop::OperatorScript::read_file(*operator_file);
      } catch (const teleop::OperatorScriptError& e) {
        throw program::SetupError(e.what());
      }
      longest_dig_s = script->duration_s();
    }
    // The plant sizes its run from its own plan (excavator-plant's safety net, max_steps): a
    // teach longer than that would be cut off by the plant, so it is refused here.
    const int per_sample = cfg.timing.subintervals_per_sample();
    const auto dig_samples = static_cast<std::uint64_t>(std::ceil(longest_dig_s / cfg.timing.sample_period_s - 1e-9));
    const std::uint64_t teach_samples = dig_samples + static_cast<std::uint64_t>(cfg.timing.hold_before_dig_samples) +
                                        static_cast<std::uint64_t>(cfg.timing.hold_after_dig_samples) + 16;
    const auto wait_ticks =
        static_cast<std::uint64_t>(std::llround(cfg.runtime.plant_wait_timeout_s / cfg.timing.subinterval_s));
    {
      const std::unique_ptr<control::DesiredTrajectory> plant_plan = program::plan_stroke(cfg, options.scenario);
      const plant::PlantNodeSettings plant_settings = plant::plant_node_settings(
          cfg, options.mode == "lockstep" ? plant::PlantMode::lockstep : plant::PlantMode::realtime,
          plant_plan->samples());
      const std::uint64_t plant_steps = plant_settings.max_steps - wait_ticks;
      if (script && teach_samples * static_cast<std::uint64_t>(per_sample) > plant_steps) {
        throw program::SetupError(
            std::string(*operator_file) + ": the script lasts " + std::to_string(script->duration_s()) +
            " s; excavator-plant with this configuration runs at most " +
            std::to_string(static_cast<double>(plant_steps) * cfg.timing.subinterval_s) +
            " s of subintervals (twice its planned stroke with the holds): shorten the script or lengthen"
            " trajectory.duration_s");
      }
    }
    if (cli.flag("check")) {
      if (!quiet) std::cout << "excavator-teleop: the operator input and the configuration are usable\n";
      return 0;
    }
    control::OperatorAssistSettings assist_settings;
    assist_settings.max_rate_rad_s = cfg.teleop.max_rate_rad_s;
    assist_settings.natural_frequency_rad_s = cfg.teleop.natural_frequency_rad_s;
    assist_settings.damping_ratio = cfg.teleop.damping_ratio;
    assist_settings.sample_period_s = cfg.timing.sample_period_s;
    assist_settings.subinterval_s = cfg.timing.subinterval_s;
    control::OperatorAssist assist(cfg.nominal, assist_settings);
    std::unique_ptr<teleop::ScriptedJoystick> scripted;
    std::unique_ptr<teleop::KeyboardJoystick> keys;
    teleop::DeflectionSource* input = nullptr;
    if (script) {
      scripted = std::make_unique<teleop::ScriptedJoystick>(*script);
      input = scripted.get();
    } else {
      keys = std::make_unique<teleop::KeyboardJoystick>("/dev/tty");
      input = keys.get();
      if (!quiet) {
        std::cout << "excavator-teleop: keyboard: w/s boom, e/d arm, r/f bucket, space centres, q ends\n" << std::flush;
      }
    }
    std::vector<teleop::TeleopSampleRecord> log_storage(static_cast<std::size_t>(teach_samples));
    teleop::TeleopLog log(log_storage);
    teleop::TeleopApp teach(assist, *input, log, cfg);

    app::LoopSettings loop;
    loop.mode = options.mode == "lockstep" ? app::LoopMode::lockstep : app::LoopMode::realtime;
    loop.subinterval_ns = static_cast<std::int64_t>(std::llround(cfg.timing.subinterval_s * 1e9));
    loop.subintervals_per_sample = per_sample;
    loop.lockstep_reply_timeout_ns =
        static_cast<std::int64_t>(std::llround(cfg.runtime.lockstep_reply_timeout_s * 1e9));
    loop.max_ticks = 2 * (teach_samples * static_cast<std::uint64_t>(per_sample) + wait_ticks);

    // The first run of every code path is slow (cold caches; page faults and code translation
    // under an emulator or user-mode Linux): in real time a first sample that took 100 ms would
    // put the loop behind for the whole teach. So, as excavator-controller does
    // (runtime.rehearse_before_loop), the loop, the link and the codec are rehearsed on an
    // in-process bus (firmware/program/dig_rehearsal), and the teleop's own application on
    // scratch copies fed the start pose, before the loop starts.
    if (cfg.runtime.rehearse_before_loop) {
      const program::ControllerAssembly firmware(cfg, options.scenario);
      (void)program::rehearse_dig(firmware.controller(), firmware.plan(), cfg);
      rehearse_teleop(
          cfg, firmware.plan().at(0).theta_rad,
          script ? static_cast<teleop::DeflectionSource&>(*scripted) : static_cast<teleop::DeflectionSource&>(*keys),
          teach_samples);
    }

    std::unique_ptr<hal::can::SocketCanBus> bus = program::open_bus(options.iface, hal::link::kControllerListensTo);
    hal::os::MonotonicClock clock;
    hal::link::ControllerLink link(*bus, clock);
    app::LoopStatistics stats;
    const hal::os::RealtimeSetupReport rt = hal::os::prepare_realtime_process(options.fifo_priority);
    if (!rt.warnings.empty()) std::cerr << "excavator-teleop: warning: " << rt.warnings;
    hal::os::install_stop_signals();

    // --- the loop: the controller's, with the teleop app behind it -----------------------
    teach.start();
    const std::uint64_t ticks =
        app::run_control_loop(loop, clock, link, app::LoopApp::of(teach), stats, &hal::os::g_stop_requested);
    keys.reset();  // the terminal gets its mode back before anything is printed

    if (!quiet) {
      std::cout << "excavator-teleop: " << ticks << " ticks, " << log.records().size() << " samples, state "
                << hal::io::to_string(teach.state()) << ", fault " << hal::io::to_string(teach.fault())
                << ", hand-over " << (teach.handover_confirmed() ? "confirmed" : "not confirmed") << '\n';
    }
    if (const auto out = cli.value("out")) {
      std::filesystem::create_directories(*out);
      write_samples(std::filesystem::path(*out) / "teleop_samples.csv", log);
      program::JsonWriter json;
      json.begin_object();
      json.key("mode").string(options.mode);
      json.key("input").string(script ? "script" : "keyboard");
      json.key("operator_script").string(operator_file ? *operator_file : std::string());
      json.key("script_duration_s").number(script ? script->duration_s() : 0.0);
      json.key("state").string(hal::io::to_string(teach.state()));
      json.key("fault").string(hal::io::to_string(teach.fault()));
      json.key("fault_tick").integer(teach.fault_tick());
      json.key("handover_confirmed").boolean(teach.handover_confirmed());
      json.key("samples").integer(log.records().size());
      json.key("log_dropped").integer(log.dropped());
      program::write_link_counters(json, link.rejections(), link.sends());
      json.key("loop");
      program::write_loop_statistics(json, stats);
      json.end_object();
      program::write_json_file(std::filesystem::path(*out) / "teleop.json", json);
    }
    if (const auto record = cli.value("record-script")) write_script(*record, log);
    if (teach.completed()) return 0;
    return teach.fault() == hal::io::FaultCode::stop_requested ? 6 : 3;
  });
}
