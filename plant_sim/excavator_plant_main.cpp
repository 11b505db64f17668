// excavator-plant: the simulated hydraulic excavator and soil as a process on a CAN bus, the
// peer of excavator-controller in the HIL runs (hal/excavator.dbc).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/config/config_file.hpp"
#include "firmware/program/bus_setup.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/json_writer.hpp"
#include "firmware/program/link_counters_json.hpp"
#include "firmware/program/loop_statistics_json.hpp"
#include "firmware/program/program_main.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "hal/link/plant_link.hpp"
#include "hal/os/monotonic_clock.hpp"
#include "hal/os/periodic_timer.hpp"
#include "hal/os/realtime_process.hpp"
#include "hal/os/stop_signal.hpp"
#include "plant_sim/plant_log_file.hpp"
#include "plant_sim/plant_node.hpp"
#include "plant_sim/plant_node_settings.hpp"
#include "plant_sim/sensor_faults.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-plant [--can IFACE] [--mode realtime|lockstep]
                       [--scenario homogeneous|bilayered|free] [--config FILE] [--out DIR]
                       [--fifo-priority N] [--quiet]
                       [--fault-silence-sensors AFTER:COUNT] [--fault-freeze-encoders AFTER]

The "true" excavator and soil of the simulation runner (RK4 every 0.001 s subinterval) on a
SocketCAN bus: publishes the joint encoders and the bucket force every subinterval, applies the
controller's cylinder force set-points with zero-order hold. Its load-holding valves are closed
until the first command and close again when commands stop (docs/RUNTIME.md).

options:
  --can IFACE         CAN interface (default vcan0); without kernel CAN, run under tools/vcan-sandbox
  --mode MODE         realtime (default): own 1 kHz clock; lockstep: one subinterval per SYNC frame
  --scenario NAME     the soil: homogeneous (default), bilayered, free (none)
  --config FILE       TOML overlaid on the built-in config/default.toml ([plant.model] for mismatch)
  --out DIR           write DIR/plant_steps.csv and DIR/plant.json
  --fifo-priority N   request SCHED_FIFO priority N (1..99); refused -> warning, not failure
  --quiet             print nothing but warnings and errors
  --fault-silence-sensors AFTER:COUNT
                      test rig: send no sensor frames for COUNT subintervals, from AFTER
                      subintervals after the first command (the fault campaign, docs/RELIABILITY.md)
  --fault-freeze-encoders AFTER
                      test rig: from AFTER subintervals after the first command the encoder frames
                      keep coming with correct CRC and counter, but their angles stay frozen
  --help              this text
  --version           the version and the git revision this program was built from

exit codes: 0 the controller finished its dig and the valves closed; 2 bad option or configuration;
            3 the valves closed because commands stopped; 4 output not written;
            5 the CAN interface cannot be opened; 6 stopped by a signal or the step limit.
)";

/// The test rig's sensor faults from the command line; UsageError naming the option.
excavator::plant::SensorFaults sensor_faults(const excavator::program::CommandLine& cli) {
  using excavator::program::UsageError;
  excavator::plant::SensorFaults faults;
  if (const auto silence = cli.value("fault-silence-sensors")) {
    try {
      faults = excavator::plant::parse_sensor_silence(*silence, faults);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--fault-silence-sensors ") + e.what());
    }
  }
  if (const auto freeze = cli.number("fault-freeze-encoders")) {
    if (*freeze < 0.0 || *freeze != std::floor(*freeze) || *freeze > 1e9) {
      throw UsageError("--fault-freeze-encoders must be a whole number of subintervals, 0 to 1e9 (got " +
                       *cli.value("fault-freeze-encoders") + ")");
    }
    faults.freeze_encoders_after_subintervals = static_cast<std::uint64_t>(*freeze);
  }
  return faults;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{
      "excavator-plant",
      kUsage,
      {"can", "mode", "scenario", "config", "out", "fifo-priority", "fault-silence-sensors", "fault-freeze-encoders"},
      {"quiet"}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    const program::BusProgramOptions options = program::bus_program_options(cli);
    const std::string& mode_name = options.mode;
    const config::Scenario scenario = options.scenario;
    const std::string scenario_name = config::to_string(scenario);
    const int fifo_priority = options.fifo_priority;
    const std::optional<std::filesystem::path>& config_file = options.config_file;
    const config::DigConfiguration cfg = config::load_dig_configuration(config_file);

    // The machine starts where the plan starts, at rest, as in excavator-sim.
    const std::unique_ptr<control::DesiredTrajectory> plan = program::plan_stroke(cfg, scenario);
    plant::ExcavatorPlant machine(cfg.plant, config::plant_soil(cfg.soil, scenario), cfg.timing.subinterval_s,
                                  plan->at(0).theta_rad);

    plant::PlantNodeSettings settings = plant::plant_node_settings(
        cfg, mode_name == "lockstep" ? plant::PlantMode::lockstep : plant::PlantMode::realtime, plan->samples());
    settings.sensor_faults = sensor_faults(cli);
    // max_steps is a few thousand subintervals: it fits std::size_t on the 32-bit targets too.
    std::vector<plant::PlantStepRecord> log_storage(static_cast<std::size_t>(settings.max_steps + 2));
    plant::PlantLog log(log_storage);

    // The real-time set-up (memory locking: every page touched, slow under user-mode Linux)
    // before the bus is opened: a lockstep controller starts as soon as this socket exists
    // (tools/hil/run-on-bus), and its first SYNC is then answered at once instead of after it.
    const hal::os::RealtimeSetupReport rt = hal::os::prepare_realtime_process(fifo_priority);
    if (!rt.warnings.empty()) std::cerr << "excavator-plant: warning: " << rt.warnings;

    const std::string& iface = options.iface;
    std::unique_ptr<hal::can::SocketCanBus> bus = program::open_bus(iface, hal::link::kPlantListensTo);
    hal::os::MonotonicClock clock;
    hal::link::PlantLink link(*bus, clock);
    hal::os::PeriodicTimer ticker;
    plant::PlantNode node(machine, link, log, clock, ticker, settings);
    hal::os::install_stop_signals();

    const plant::PlantRunReport report = node.run(&hal::os::g_stop_requested);
    // The controller still runs its last tick on the answer just sent. On one CPU at the same
    // SCHED_FIFO priority (lockstep inside tools/vcan-sandbox) it would wait until this
    // process had written its files (about 40 ms under user-mode Linux, a quarter of a
    // lockstep loop): let it go first.
    clock.yield();

    if (!cli.flag("quiet")) {
      std::cout << "excavator-plant: " << machine.steps() << " subintervals, ended " << plant::to_string(report.exit)
                << ", valves closed at subinterval " << report.lock_step << " ("
                << (report.lock_step - report.last_command_step) << " after the last command), rejected frames "
                << link.rejections().total() << '\n';
    }
    if (const auto out = cli.value("out")) {
      std::filesystem::create_directories(*out);
      plant::write_plant_log(std::filesystem::path(*out) / "plant_steps.csv", log.records());
      const hal::link::RejectionCounters& rj = link.rejections();
      program::JsonWriter json;
      json.begin_object();
      json.key("mode").string(mode_name);
      json.key("scenario").string(scenario_name);
      json.key("exit").string(plant::to_string(report.exit));
      json.key("lock_reason").string(hal::io::to_string(report.lock_reason));
      json.key("lock_step").integer(report.lock_step);
      json.key("last_command_step").integer(report.last_command_step);
      json.key("subintervals_from_last_command_to_lock").integer(report.lock_step - report.last_command_step);
      json.key("on_schedule_subintervals_without_command_at_lock").integer(report.quiet_subintervals_at_lock);
      // Six significant digits, as this file has always carried it (an ostream's default);
      // null where the command's time was not read (lockstep, plant_node.hpp).
      json.key("ms_from_last_command_to_lock");
      if (report.last_command_ns < 0) {
        json.null();
      } else {
        json.number(static_cast<double>(report.lock_ns - report.last_command_ns) / 1e6, 6);
      }
      json.key("steps").integer(machine.steps());
      json.key("duplicate_syncs").integer(report.duplicate_syncs);
      json.key("skipped_syncs").integer(report.skipped_syncs);
      json.key("end_stop_hits").integer(machine.end_stop_hits());
      json.key("log_dropped").integer(log.dropped());
      program::write_link_counters(json, rj, link.sends());
      json.key("loop");
      program::write_loop_statistics(json, report.loop);
      json.end_object();
      program::write_json_file(std::filesystem::path(*out) / "plant.json", json);
    }
    switch (report.exit) {
      case plant::PlantExit::dig_complete: return 0;
      case plant::PlantExit::command_loss: return 3;
      default: return 6;
    }
  });
}
