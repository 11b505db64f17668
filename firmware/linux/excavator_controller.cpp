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
#include "firmware/program/controller_assembly.hpp"
#include "firmware/program/controller_log_file.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/dig_rehearsal.hpp"
#include "firmware/program/json_writer.hpp"
#include "firmware/program/link_counters_json.hpp"
#include "firmware/program/loop_statistics_json.hpp"
#include "firmware/program/program_main.hpp"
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

exit codes: 0 dig done (handed over to the plant's locked valves); 2 bad option or configuration;
            3 the dig ended in safe hold (a fault); 4 output not written; 5 the CAN interface
            cannot be opened; 6 stopped by SIGTERM or SIGINT (safe hold, fault stop_requested,
            reported on the bus at the next tick, outputs written).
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
    program::ControllerAssembly firmware(cfg, scenario);
    app::DigControllerApp& dig = firmware.app();
    const app::ControllerLog& log = firmware.log();

    const std::string& iface = options.iface;
    std::unique_ptr<hal::can::SocketCanBus> bus = program::open_bus(iface, hal::link::kControllerListensTo);
    hal::os::MonotonicClock clock;
    hal::link::ControllerLink link(*bus, clock);
    app::LoopStatistics stats;
    const app::LoopSettings loop =
        firmware.loop_settings(mode_name == "lockstep" ? app::LoopMode::lockstep : app::LoopMode::realtime);

    // The rehearsal first, at the default priority: under an emulator it takes a while.
    program::RehearsalReport rehearsal;
    std::int64_t rehearsal_ns = 0;
    if (cfg.runtime.rehearse_before_loop) {
      const std::int64_t before_ns = clock.now_ns();
      rehearsal = program::rehearse_dig(firmware.controller(), firmware.plan(), cfg);
      rehearsal_ns = clock.now_ns() - before_ns;
    }

    const hal::os::RealtimeSetupReport rt = hal::os::prepare_realtime_process(fifo_priority);
    if (!rt.warnings.empty()) std::cerr << "excavator-controller: warning: " << rt.warnings;
    hal::os::install_stop_signals();

    // --- the loop: no allocation from here to its end ------------------------------------
    dig.start();
    const std::uint64_t allocations_before = hal::os::heap_allocations();
    const std::uint64_t ticks = app::run_control_loop(loop, clock, link, dig, stats, &hal::os::g_stop_requested);
    const std::uint64_t allocations_after = hal::os::heap_allocations();

    const bool done = dig.completed();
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
      json.key("last_complete_sensor_tick_before_fault").integer(dig.last_complete_tick_before_fault());
      json.key("fault_catch_up_ticks").integer(dig.fault_catch_up_ticks());
      json.key("hold_start_tick").integer(dig.hold_start_tick());
      json.key("handover_tick").integer(dig.handover_tick());
      json.key("handover_confirmed").boolean(dig.handover_confirmed());
      json.key("heap_allocations_in_loop").integer(allocations_after - allocations_before);
      json.key("allocations_counted").boolean(hal::os::heap_allocations_counted());
      json.key("memory_locked").boolean(rt.memory_locked);
      json.key("fifo_scheduling").boolean(rt.fifo_scheduling);
      json.key("log_dropped").integer(log.dropped());
      program::write_link_counters(json, rj, link.sends());
      json.key("frames_refused_by_bus").integer(link.sends().bus_refused);
      json.key("rehearsal").begin_object();
      json.key("ran").boolean(rehearsal.ran);
      json.key("ticks").integer(rehearsal.ticks);
      json.key("commands").integer(rehearsal.commands);
      json.key("final_state").string(rehearsal.ran ? hal::io::to_string(rehearsal.final_state) : "none");
      json.key("wall_s").number(static_cast<double>(rehearsal_ns) * 1e-9);
      json.end_object();
      json.key("loop");
      program::write_loop_statistics(json, stats);
      json.end_object();
      program::write_json_file(std::filesystem::path(*out) / "controller.json", json);
    }
    if (done) return 0;
    return dig.fault() == hal::io::FaultCode::stop_requested ? 6 : 3;
  });
}
