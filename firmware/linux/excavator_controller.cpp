// excavator-controller: the digging-controller firmware as a Linux process on a CAN bus.
//
// This is the board-support entry point: it is the only code of the controller that talks to
// the OS (configuration file, SocketCAN, clock, memory locking, log files). Everything between
// "the loop starts" and "the loop ends" is the OS-free firmware (firmware/app, firmware/control)
// behind the HAL interfaces, with no heap allocation: the process counts its own allocations
// over the loop and reports them.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <sys/utsname.h>
#include <vector>

#include "firmware/app/control_loop.hpp"
#include "firmware/app/dig_controller_app.hpp"
#include "firmware/config/config_file.hpp"
#include "firmware/program/bus_setup.hpp"
#include "firmware/program/controller_log_file.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/json_writer.hpp"
#include "firmware/program/link_counters_json.hpp"
#include "firmware/program/loop_statistics_json.hpp"
#include "firmware/program/program_main.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "hal/link/controller_link.hpp"
#include "hal/os/allocation_counter.hpp"
#include "hal/os/monotonic_clock.hpp"
#include "hal/os/realtime_process.hpp"
#include "hal/os/stop_signal.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-controller [--can IFACE] [--mode realtime|lockstep]
                            [--scenario homogeneous|bilayered|free] [--config FILE]
                            [--reduced-model] [--out DIR] [--fifo-priority N] [--quiet]

The digging controller on a SocketCAN bus: reads the joint encoders and the bucket force
sensor (hal/excavator.dbc), runs the computed-torque + PD position-force law every 0.01 s
sample and sends the cylinder force set-points. State machine boot -> wait_for_plant -> hold
-> dig -> done; any fault -> safe_hold (commands stop; docs/RUNTIME.md).

options:
  --can IFACE         CAN interface (default vcan0); without kernel CAN, run under tools/vcan-sandbox
  --mode MODE         realtime (default): own 1 kHz clock (clock_nanosleep, absolute deadlines);
                      lockstep: one SYNC frame per subinterval, waits for the plant's answer
  --scenario NAME     the plan's scenario (homogeneous, bilayered, free); must match the plant's
  --config FILE       TOML overlaid on the built-in config/default.toml
  --reduced-model     controller model without Coriolis/centripetal terms
  --out DIR           write DIR/controller_samples.csv and DIR/controller.json
  --fifo-priority N   request SCHED_FIFO priority N (1..99); refused -> warning, not failure
  --quiet             print nothing but warnings and errors
  --help              this text
  --version           the version and the git revision this program was built from

exit codes: 0 dig done; 2 bad option or configuration; 3 the dig ended in safe hold (a fault);
            4 output not written; 5 the CAN interface cannot be opened.
)";

/// The machine uname(2) reports for this process ("x86_64", "aarch64", "armv7l"; under
/// qemu-user the emulated one), for controller.json: which processor ran the controller.
/// "unknown" if uname fails, which Linux documents only for an invalid buffer.
std::string machine_name() {
  utsname names{};
  return ::uname(&names) == 0 ? std::string(names.machine) : std::string("unknown");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{"excavator-controller",
                                  kUsage,
                                  {"can", "mode", "scenario", "config", "out", "fifo-priority"},
                                  {"reduced-model", "quiet"}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    const program::BusProgramOptions options = program::bus_program_options(cli);
    const std::string& mode_name = options.mode;
    const config::Scenario scenario = options.scenario;
    const std::string scenario_name = config::to_string(scenario);
    const int fifo_priority = options.fifo_priority;
    const std::optional<std::filesystem::path>& config_file = options.config_file;
    config::DigConfiguration cfg = config::load_dig_configuration(config_file);
    if (cli.flag("reduced-model")) cfg.controller.reduced_model = true;
    const bool quiet = cli.flag("quiet");

    // --- initialisation: everything that allocates happens here -------------------------
    const std::unique_ptr<control::DesiredTrajectory> plan = program::plan_stroke(cfg, scenario);
    control::ControllerSettings settings;
    if (!config::controller_settings(cfg.controller, settings)) {
      throw config::ConfigError("controller", "invalid controller transient specification");
    }
    const control::DiggingController controller(cfg.nominal, settings);
    const int per_sample = cfg.timing.subintervals_per_sample();
    control::DigTask task(controller, *plan, per_sample, cfg.timing.subinterval_s, cfg.timing.hold_before_dig_samples);
    const std::size_t samples = plan->samples() + static_cast<std::size_t>(cfg.timing.hold_before_dig_samples) +
                                static_cast<std::size_t>(cfg.timing.hold_after_dig_samples) + 16;
    std::vector<app::ControllerSampleRecord> log_storage(samples);
    app::ControllerLog log(log_storage);
    app::DigControllerApp dig(task, log, cfg.timing, cfg.runtime, cfg.nominal.joint_limits);

    const std::string& iface = options.iface;
    std::unique_ptr<hal::can::SocketCanBus> bus = program::open_bus(iface, hal::link::kControllerListensTo);
    hal::os::MonotonicClock clock;
    hal::link::ControllerLink link(*bus, clock);
    app::LoopStatistics stats;
    app::LoopSettings loop;
    loop.mode = mode_name == "lockstep" ? app::LoopMode::lockstep : app::LoopMode::realtime;
    loop.subinterval_ns = static_cast<std::int64_t>(std::llround(cfg.timing.subinterval_s * 1e9));
    loop.subintervals_per_sample = per_sample;
    loop.lockstep_reply_timeout_ns =
        static_cast<std::int64_t>(std::llround(cfg.runtime.lockstep_reply_timeout_s * 1e9));
    // Safety net: waiting for the plant, the hold, the plan, the hold after it, and as much again.
    loop.max_ticks =
        2 * (static_cast<std::uint64_t>(samples) * static_cast<std::uint64_t>(per_sample) +
             static_cast<std::uint64_t>(std::llround(cfg.runtime.plant_wait_timeout_s / cfg.timing.subinterval_s)));

    const hal::os::RealtimeSetupReport rt = hal::os::prepare_realtime_process(fifo_priority);
    if (!rt.warnings.empty()) std::cerr << "excavator-controller: warning: " << rt.warnings;
    hal::os::install_stop_signals();

    // --- the loop: no allocation from here to its end ------------------------------------
    dig.start();
    const std::uint64_t allocations_before = hal::os::heap_allocations();
    const std::uint64_t ticks = app::run_control_loop(loop, clock, link, dig, stats);
    const std::uint64_t allocations_after = hal::os::heap_allocations();

    const bool done = dig.state() == hal::io::ControllerState::done && dig.finished();
    if (!quiet) {
      std::cout << "excavator-controller: " << ticks << " ticks, state " << hal::io::to_string(dig.state())
                << ", fault " << hal::io::to_string(dig.fault()) << ", rejected frames " << link.rejections().total()
                << ", heap allocations in loop " << (allocations_after - allocations_before) << '\n';
    }
    if (const auto out = cli.value("out")) {
      std::filesystem::create_directories(*out);
      program::write_controller_log(std::filesystem::path(*out) / "controller_samples.csv", log.records());
      const hal::link::RejectionCounters& rj = link.rejections();
      program::JsonWriter json;
      json.begin_object();
      json.key("mode").string(mode_name);
      json.key("scenario").string(scenario_name);
      json.key("controller_machine").string(machine_name());
      json.key("state").string(hal::io::to_string(dig.state()));
      json.key("fault").string(hal::io::to_string(dig.fault()));
      json.key("fault_tick").integer(dig.fault_tick());
      json.key("last_complete_sensor_tick").integer(dig.last_complete_tick());
      json.key("fault_catch_up_ticks").integer(dig.fault_catch_up_ticks());
      json.key("hold_start_tick").integer(dig.hold_start_tick());
      json.key("heap_allocations_in_loop").integer(allocations_after - allocations_before);
      json.key("allocations_counted").boolean(hal::os::heap_allocations_counted());
      json.key("memory_locked").boolean(rt.memory_locked);
      json.key("fifo_scheduling").boolean(rt.fifo_scheduling);
      json.key("log_dropped").integer(log.dropped());
      program::write_link_counters(json, rj, link.sends());
      json.key("frames_refused_by_bus").integer(link.sends().bus_refused);
      json.key("loop");
      program::write_loop_statistics(json, stats);
      json.end_object();
      program::write_json_file(std::filesystem::path(*out) / "controller.json", json);
    }
    return done ? 0 : 3;
  });
}
