// excavator-trace: reads a CAN bus log in the candump log format with the bus protocol's
// DBC. The log goes through hal/can/candump_log (the project's one reader of the format), the
// meaning through the generated codec and hal/protocol's E2E receiver, so a trace reads here
// exactly as the firmware would have read the bus. Scripts and tests read logs through its
// `frames` and `stats --json` instead of parsing lines themselves. `monitor` reads a live
// SocketCAN interface with the same analysis; `plot` is tools/trace's, drawn from `decode --csv`.
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "firmware/program/dig_options.hpp"
#include "firmware/program/program_main.hpp"
#include "tools/excavator_trace/id_selection.hpp"
#include "tools/excavator_trace/monitor_command.hpp"
#include "tools/excavator_trace/replay_command.hpp"
#include "tools/excavator_trace/signal_selection.hpp"
#include "tools/excavator_trace/trace_commands.hpp"
#include "tools/excavator_trace/trace_reader.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-trace decode LOG [--csv [--signal NAMES]] [--id IDS]
       excavator-trace frames LOG [--id IDS]
       excavator-trace stats LOG [--json] [--id IDS]
       excavator-trace log LOG [--id IDS]
       excavator-trace cut LOG [--from S] [--to S] [--out OUT] [--id IDS]
       excavator-trace diff A B [--id IDS]
       excavator-trace replay LOG --node controller|plant [--scenario NAME] [--config FILE]
                       [--reduced-model] [--out DIR]
       excavator-trace monitor [--can IFACE] [--duration S] [--interval S]
       tools/trace plot LOG [--signal NAME]... -o PNG   (drawn from decode --csv; see below)

Reads LOG, a CAN bus log in the can-utils candump log format ("(1700000000.000000) vcan0
100#58A58661793E1900", what candump -l/-L/-x, tools/dig, excavator-bus-recorder and
python-can's CanutilsLogWriter write; '-' reads standard input), with the bus protocol of
hal/excavator.dbc built in. Every frame is listed: classical standard and extended data
frames, remote requests, error frames and CAN FD frames; blank lines are skipped.

decode   one row per frame: t_s, iface, id, message, alive counter, E2E verdict, and the
         signals in physical units ("!out_of_range": beyond the DBC limits, or an enum value
         without VAL_ entry). Frames that are no DBC message show as "foreign" (or "error")
         with their kind and data. The E2E verdict is hal/protocol's E2eReceiver's, one per
         ID, with max_delta_counter 1 and no timeout: initial, ok, repeated,
         wrong_sequence(lost=N) (N frames missing by the counter), bad_crc, wrong_length.
  --csv  long form instead, header t,id,message,signal,value,unit, one row per signal per
         frame with the value in physical units (an enum signal: its raw value) and the DBC
         unit. Each DBC frame starts with the pseudo-signal row `e2e` whose value is the
         verdict (ok, initial, repeated, wrong_sequence, bad_crc, wrong_length); a frame of
         the wrong length has no signal rows. A frame that is no DBC message is one row
         with message foreign (error for error frames), signal `frame` and as value the
         frame as candump writes it (123#DEADBEEF, 1ABCDE12##1AABB, 20000080#...).
  --signal NAMES  with --csv: only these signals, comma separated, each a DBC signal name
         (Theta2: in every message that has it; PlantStatus.FaultCode: in that one); only the
         frames of their messages are listed, each with its e2e row. An unknown name is exit
         2, with every signal of the DBC listed.
frames   one CSV row per frame, header t_s,iface,id_hex,kind,flags,dlc,len,data_hex,
         direction,wire_bits: t_s seconds with 6 decimals; id_hex as the log writes it
         (0x + 3 digits standard, 8 extended; an error frame's is 0x2... = CAN_ERR_FLAG |
         classes); kind data, remote, error or fd; flags '+'-joined from ext (29-bit id) and
         the FD flags brs, esi, fdf; dlc the DLC field (raw DLC, FD code); len the data bytes
         (remote: the requested length); data_hex upper case; direction R, T or empty;
         wire_bits the bit times of a classical frame with its actual stuff bits and the
         3-bit intermission (empty for error and FD frames).
stats    per identifier and kind: message, frames, mean period and jitter (standard
         deviation of the intervals), the DBC period, counter gaps (frames whose alive
         counter skipped ahead) and the frames they lost, CRC failures, out-of-range frames
         (E2E-accepted frames with a value beyond its limits), E2E outcomes; then the bus load
         at the DBC's bit rate over the log's time span, with every frame's exact stuff bits
         and with worst-case stuffing (the planning budget of docs/PROTOCOL.md). Error and CAN
         FD frames are counted but not in the load.
  --json the same as one JSON object: frames, span_s, bit_rate_bit_per_s, bus_load and
         bus_load_worst_case (fractions of the bit time, null for a log that spans no time),
         frames_not_in_bus_load, and by_id keyed like "0x181" ("0x100 remote", "0x123 fd",
         "0x20000080" for error frames), each with message, kind, frames, mean_period_s,
         jitter_s, dbc_period_s, counter_gaps, lost_frames, crc_failures, out_of_range, e2e
         (outcome counts), wire_bits, worst_case_wire_bits, bus_load; the E2E fields are null
         for frames that are no DBC message.
log      the frames again as candump's canonical log lines (upper-case hex, 3 or 8 identifier
         digits, one space before the name).
cut      the frames from --from S to --to S seconds after the log's first frame (both
         inclusive; defaults: the whole log) as canonical log lines, their timestamps kept, to
         standard output or --out OUT.
diff     compares logs A and B per message stream: each identifier's (and kind's) sequence of
         frames, bit for bit (length, data, E2E CRC and alive counter); timestamps and the
         interleaving of the streams are not compared, since they depend on the host. Prints
         "equal: ..." (exit 0), or the streams that differ and the first difference in time,
         with its line and time in both logs and every signal decoded side by side, a '*'
         marking what differs (exit 1). Two lockstep digs may differ in how often the
         controller asked for the initial state (SYNC(0) again after each reply timeout, until
         the plant answers: docs/RUNTIME.md); that shows as a difference of the 0x080 stream.
replay   feeds one node of the dig, the controller or the plant, everything the other side
         sent in LOG, in the recorded order, and runs it in virtual time (no bus, no sleeping:
         the firmware's loop behind its ControllerLink, or excavator-plant's PlantNode behind
         its PlantLink, as the programs build them). Every frame the node sends is compared
         with the recorded one per message stream, bit for bit, as diff does. Lockstep traces
         (with SYNC frames) replay exactly; a real-time trace is replayed on its recorded times
         and the share of frames reproduced is reported (docs/TRACES.md says why it may be
         below 100 %). Frames with the node's identifiers that it cannot have sent (bad CRC,
         an alive counter that does not step) are left out, as from a third node. Prints the
         account and, for a mismatch, the first difference in time decoded signal by signal,
         recorded against replayed (exit 1).
  --node NODE      controller or plant (required)
  --scenario NAME  the dig's scenario, as the programs take it: homogeneous (default),
                   bilayered, free
  --config FILE    TOML overlaid on the built-in config/default.toml, as the programs take it
  --reduced-model  the controller's model without Coriolis/centripetal terms (--node controller)
  --out DIR        also write DIR/replayed.log (the node's frames, candump format, each at the
                   time of the recorded frame it is compared with) and DIR/replay.json
                   (frames_compared, mismatches, share_reproduced, per stream counts, and
                   first_mismatch: null or {t, id, message, frame_in_stream, line, recorded,
                   replayed, signals: {name: [recorded, replayed]}})
monitor  a live view of a SocketCAN interface (as can-utils' cansniffer): per signal of each
         DBC message seen its last value accepted by E2E (with the unit; "!out_of_range"
         beyond the DBC limits), the message's rate over the last interval (rate_Hz) beside
         the DBC's (dbc_Hz), its frames, its last E2E verdict (as decode's) and the count of
         every verdict; frames that are no DBC message one row per identifier (64 at most,
         any further ones share the row "other"), with the last frame as candump writes it.
         The verdicts start afresh: a message's first frame seen is `initial`. The header
         counts frames and what the kernel dropped (receive queue full). On a terminal the
         table is redrawn in place (ANSI) until Ctrl-C; when standard output is no terminal,
         or with --duration, a plain table is printed every --interval seconds, a blank line
         after each, and a last one at the end. No LOG: the frames come from the interface
         (every kind, as excavator-bus-recorder receives them).
  --can IFACE      the CAN interface (default vcan0; inside tools/vcan-sandbox vcan0 is up)
  --duration S     end after S seconds (0 < S <= 86400); default: until SIGINT or SIGTERM
  --interval S     seconds between tables, also the rates' window (0.05 <= S <= 3600; default 1)
plot     not drawn by this program: `tools/trace plot LOG [--signal NAME]... -o PNG` (a
         Python script with matplotlib, tools/excavator_trace/plot_signals.py) plots the
         values of `decode --csv --signal` over time, one subplot per signal, in the DBC's
         units; frames E2E rejected are not plotted as values (tools/trace plot --help).

options:
  --id IDS   only these identifiers: hexadecimal, comma separated (--id 0x181,182); error
             frames never match. stats still takes the time span of the whole log, so
             bus_load is then the share of these identifiers.
  --help     this text
  --version  the version and the git revision this program was built from

exit codes: 0 done (diff, replay: equal); 1 diff: the logs differ, replay: a frame differs;
            2 bad usage, a bad --config, or a malformed line in LOG (the message says
            "LOG:LINE: column C: reason"; replay then replays nothing), or a LOG replay cannot
            use (no frame of either node, mode not told); 4 LOG cannot be read or OUT cannot
            be written.
            monitor: 0 the duration ended or SIGINT/SIGTERM came; 2 also IFACE is no CAN
            interface (none of that name, not CAN, a kernel without CAN: the message says how
            to get one); 5 IFACE exists but cannot be opened (down, a failing system call).
)";

void require_only(const excavator::program::CommandLine& cli, const std::string& command, const std::string& flag,
                  const std::string& owner) {
  if (cli.flag(flag) && command != owner) {
    throw excavator::program::UsageError("--" + flag + " applies to '" + owner + "' only");
  }
}

/// A log named on the command line: a file, or standard input for "-".
class InputLog {
 public:
  explicit InputLog(const std::string& path) {
    if (path != "-") {
      file_.open(path, std::ios::binary);
      if (!file_) throw std::runtime_error("cannot read " + path);
    }
    reader_.emplace(path == "-" ? std::cin : file_, path == "-" ? "<stdin>" : path);
  }
  excavator::trace::TraceReader& reader() { return *reader_; }

 private:
  std::ifstream file_;
  std::optional<excavator::trace::TraceReader> reader_;
};

/// --from / --to of `cut`: seconds ≥ 0 after the first frame, from ≤ to.
excavator::trace::TimeWindow time_window(const excavator::program::CommandLine& cli) {
  excavator::trace::TimeWindow window;
  const auto from_s = cli.number("from");
  const auto to_s = cli.number("to");
  constexpr double kLongestS = 9.0e9;  // beyond any log: the int64 nanoseconds stay exact enough
  if (from_s && !(*from_s >= 0.0 && *from_s <= kLongestS)) {
    throw excavator::program::UsageError("--from must be seconds after the first frame, 0 or more");
  }
  if (to_s && !(*to_s >= 0.0 && *to_s <= kLongestS)) {
    throw excavator::program::UsageError("--to must be seconds after the first frame, 0 or more");
  }
  if (from_s && to_s && *from_s > *to_s) throw excavator::program::UsageError("--from must not be after --to");
  if (from_s) window.from_ns = static_cast<std::int64_t>(std::llround(*from_s * 1e9));
  if (to_s) window.to_ns = static_cast<std::int64_t>(std::llround(*to_s * 1e9));
  return window;
}

int run_cut(const excavator::program::CommandLine& cli, excavator::trace::TraceReader& reader,
            const excavator::trace::IdSelection& ids, const excavator::trace::TimeWindow& window) {
  const auto out_path = cli.value("out");
  if (!out_path) {
    excavator::trace::write_cut(reader, ids, window, std::cout);
    std::cout.flush();
    if (!std::cout) throw std::runtime_error("cannot write the output");
    return excavator::program::kExitDone;
  }
  std::ofstream out(*out_path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + *out_path);
  excavator::trace::write_cut(reader, ids, window, out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + *out_path);
  return excavator::program::kExitDone;
}

/// The options of `replay`, checked before the log is read.
excavator::trace::ReplayOptions replay_options(const excavator::program::CommandLine& cli) {
  using excavator::program::UsageError;
  excavator::trace::ReplayOptions options;
  const auto node = cli.value("node");
  if (!node) throw UsageError("replay needs --node controller or --node plant");
  if (*node == "controller") {
    options.node = excavator::trace::ReplayNode::controller;
  } else if (*node == "plant") {
    options.node = excavator::trace::ReplayNode::plant;
  } else {
    throw UsageError("--node must be controller or plant (got '" + *node + "')");
  }
  options.scenario = excavator::program::scenario_option(cli);
  options.config_file = excavator::program::config_option(cli);
  options.reduced_model = cli.flag("reduced-model");
  if (options.reduced_model && options.node != excavator::trace::ReplayNode::controller) {
    throw UsageError("--reduced-model applies to --node controller only (the plant's model is [plant.model])");
  }
  if (const auto out = cli.value("out")) options.out_dir = *out;
  return options;
}

/// `monitor`: its options checked, then the live view on standard output.
int run_monitor_command(const excavator::program::CommandLine& cli) {
  using excavator::program::UsageError;
  if (cli.positional().size() > 1) {
    throw UsageError("monitor reads a CAN interface (--can IFACE), not a log: unexpected argument '" +
                     cli.positional()[1] + "'");
  }
  for (const char* option : {"id", "out", "from", "to", "node", "scenario", "config"}) {
    if (cli.value(option)) throw UsageError(std::string("--") + option + " does not apply to 'monitor'");
  }
  for (const char* flag : {"csv", "json", "reduced-model"}) {
    if (cli.flag(flag)) throw UsageError(std::string("--") + flag + " does not apply to 'monitor'");
  }
  excavator::trace::MonitorOptions options;
  options.interface_name = cli.value_or("can", "vcan0");
  constexpr double kLongestDurationS = 86400.0;
  constexpr double kShortestIntervalS = 0.05;
  constexpr double kLongestIntervalS = 3600.0;
  if (const auto duration_s = cli.number("duration")) {
    if (!(*duration_s > 0.0 && *duration_s <= kLongestDurationS)) {
      throw UsageError("--duration must be seconds in (0, 86400]");
    }
    options.duration_s = *duration_s;
  }
  if (const auto interval_s = cli.number("interval")) {
    if (!(*interval_s >= kShortestIntervalS && *interval_s <= kLongestIntervalS)) {
      throw UsageError("--interval must be seconds in [0.05, 3600]");
    }
    options.interval_s = *interval_s;
  }
  options.redraw_in_place = !options.duration_s && ::isatty(STDOUT_FILENO) == 1;
  return excavator::trace::run_monitor(options, std::cout, std::cerr);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{
      "excavator-trace",
      kUsage,
      {"id", "from", "to", "out", "node", "scenario", "config", "signal", "can", "duration", "interval"},
      {"csv", "json", "reduced-model"}};
  std::ios::sync_with_stdio(false);  // large logs: no per-character sync with C stdio
  return program::run_program(info, argc, argv, [&info](const program::CommandLine& cli) {
    const auto& args = cli.positional();
    if (args.empty()) {
      throw program::UsageError("a command is required: decode, frames, stats, log, cut, diff, replay or monitor");
    }
    const std::string& command = args[0];
    if (command == "plot") {
      throw program::UsageError(
          "plot is tools/trace plot LOG [--signal NAME]... -o PNG (matplotlib draws it from 'decode --csv')");
    }
    if (command != "decode" && command != "frames" && command != "stats" && command != "log" && command != "cut" &&
        command != "diff" && command != "replay" && command != "monitor") {
      throw program::UsageError("unknown command '" + command +
                                "' (decode, frames, stats, log, cut, diff, replay or monitor; plot is tools/trace's)");
    }
    for (const char* option : {"can", "duration", "interval"}) {
      if (cli.value(option) && command != "monitor")
        throw program::UsageError(std::string("--") + option + " applies to 'monitor' only");
    }
    if (cli.value("signal") && !(command == "decode" && cli.flag("csv"))) {
      throw program::UsageError("--signal applies to 'decode --csv' only");
    }
    if (command == "monitor") return run_monitor_command(cli);
    const std::size_t logs = command == "diff" ? 2 : 1;
    if (args.size() < 1 + logs) {
      throw program::UsageError(
          command + (logs == 2 ? " needs two logs, A and B" : " needs LOG (a file, or - for standard input)"));
    }
    if (args.size() > 1 + logs) throw program::UsageError("unexpected argument '" + args[1 + logs] + "'");
    require_only(cli, command, "csv", "decode");
    require_only(cli, command, "json", "stats");
    require_only(cli, command, "reduced-model", "replay");
    for (const char* option : {"from", "to"}) {
      if (cli.value(option) && command != "cut")
        throw program::UsageError(std::string("--") + option + " applies to 'cut' only");
    }
    if (cli.value("out") && command != "cut" && command != "replay") {
      throw program::UsageError("--out applies to 'cut' and 'replay' only");
    }
    for (const char* option : {"node", "scenario", "config"}) {
      if (cli.value(option) && command != "replay")
        throw program::UsageError(std::string("--") + option + " applies to 'replay' only");
    }
    if (cli.value("id") && command == "replay") {
      throw program::UsageError("--id does not apply to 'replay' (every stream of the node is compared)");
    }
    const std::optional<trace::ReplayOptions> replay =
        command == "replay" ? std::optional(replay_options(cli)) : std::nullopt;
    const trace::IdSelection ids = cli.value("id") ? trace::IdSelection::parse(*cli.value("id")) : trace::IdSelection{};
    const trace::SignalSelection signals =
        cli.value("signal") ? trace::SignalSelection::parse(*cli.value("signal")) : trace::SignalSelection{};

    const trace::TimeWindow window = command == "cut" ? time_window(cli) : trace::TimeWindow{};
    InputLog first(args[1]);
    trace::TraceReader& reader = first.reader();
    try {
      if (command == "decode" && cli.flag("csv")) {
        trace::write_decode_csv(reader, ids, signals, std::cout);
      } else if (command == "decode") {
        trace::write_decode_table(reader, ids, std::cout);
      } else if (command == "frames") {
        trace::write_frames_csv(reader, ids, std::cout);
      } else if (command == "stats") {
        trace::write_statistics(reader, ids, cli.flag("json"), std::cout);
      } else if (command == "cut") {
        return run_cut(cli, reader, ids, window);
      } else if (command == "replay") {
        const bool equal = trace::write_replay(reader, *replay, std::cout);
        std::cout.flush();
        return equal ? program::kExitDone : 1;
      } else if (command == "diff") {
        if (args[1] == "-" && args[2] == "-") throw program::UsageError("diff: A and B cannot both be standard input");
        InputLog second(args[2]);
        const bool equal = trace::write_diff(reader, second.reader(), ids, std::cout);
        std::cout.flush();
        return equal ? program::kExitDone : 1;
      } else {
        trace::write_canonical_log(reader, ids, std::cout);
      }
    } catch (const trace::TraceInputError& e) {
      std::cout.flush();
      std::cerr << info.name << ": " << e.what() << '\n';
      return program::kExitUsage;
    }
    std::cout.flush();
    if (!std::cout) throw std::runtime_error("cannot write the output");
    return program::kExitDone;
  });
}
