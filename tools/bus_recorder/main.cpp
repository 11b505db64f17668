// excavator-bus-recorder: records every frame on a CAN interface to a file in the can-utils
// candump log format ("(1700000000.000000) vcan0 123#DEADBEEF", what `candump -L` writes and
// canplayer reads), until SIGINT or SIGTERM.
//
// Why not candump itself: candump makes two system calls per frame. Where system calls are
// expensive (user-mode Linux, about 0.1 ms each) that alone takes most of a CPU at the
// 4 frames per millisecond of a dig and starves the processes it records. This recorder
// wakes every few milliseconds and drains the queue in batches (recvmmsg) through
// hal::can::SocketCanCapture, which lets every kind of frame in, and formats with the
// project's one candump writer: the same lines, a few system calls per wake-up. A frame the
// kernel dropped because the queue overflowed is counted, reported and makes the exit status 1.
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "firmware/config/config_file.hpp"
#include "firmware/program/dig_options.hpp"
#include "firmware/program/program_main.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/can/linux/socket_can_capture.hpp"
#include "hal/os/monotonic_clock.hpp"
#include "hal/os/stop_signal.hpp"
#include "tools/bus_recorder/lockstep_timeline.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-bus-recorder --out FILE [--can IFACE] [--period-ms MS]
                              [--time kernel|machine] [--config FILE]

Records every frame on IFACE (default vcan0) to FILE in the candump log format (as
`candump -L`): standard and extended identifiers, data and remote frames, error frames, and
CAN FD frames where the kernel delivers them. Runs until SIGINT or SIGTERM; then writes FILE
and prints how many frames it holds, beside the count of frames the interface received.

options:
  --out FILE       the log to write (replaced)
  --can IFACE      CAN interface (default vcan0)
  --period-ms MS   how often the receive queue is drained (default 5)
  --time kernel    stamp each frame with the kernel's receive time (default; what candump does)
  --time machine   for a lockstep dig: stamp each frame with the machine's time, SYNC(k) at
                   t0 + k x subinterval and the frames of a subinterval after it, in order
                   (docs/RUNTIME.md), so that canplayer replays the dig at its true speed and
                   the periods in the log are the DBC's. Frames before the first SYNC keep the
                   kernel's time; after the SYNCs stop, time runs on as the kernel's.
  --config FILE    the configuration the dig runs with (its timing.subinterval_s places the
                   frames with --time machine; default: the built-in config/default.toml)
  --help           this text
  --version        the version and the git revision this program was built from

exit codes: 0 recorded; 1 frames were lost (queue overflow; the log is incomplete);
            2 bad option or configuration; 4 FILE cannot be written; 5 the interface cannot
            be opened.
)";

/// The interface's own count of received frames (/sys/class/net/IFACE/statistics/rx_packets),
/// or nullopt where there is none (not Linux sysfs). vcan counts every frame sent on it.
std::optional<std::uint64_t> interface_rx_packets(const std::string& iface) {
  std::ifstream counter("/sys/class/net/" + iface + "/statistics/rx_packets");
  std::uint64_t value = 0;
  if (counter >> value) return value;
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{"excavator-bus-recorder", kUsage, {"out", "can", "period-ms", "time", "config"}, {}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    if (!cli.positional().empty()) throw program::UsageError("unexpected argument '" + cli.positional().front() + "'");
    const auto out = cli.value("out");
    if (!out) throw program::UsageError("--out FILE is required");
    const double period_ms = cli.number("period-ms").value_or(5.0);
    if (!(period_ms > 0.0 && period_ms <= 1000.0)) throw program::UsageError("--period-ms must be in (0, 1000]");
    const std::string iface = cli.value_or("can", "vcan0");
    const std::string time_base = cli.value_or("time", "kernel");
    if (time_base != "kernel" && time_base != "machine") {
      throw program::UsageError("--time must be kernel or machine (got '" + time_base + "')");
    }
    const config::DigConfiguration cfg = config::load_dig_configuration(program::config_option(cli));
    std::optional<tools::LockstepTimeline> timeline;
    if (time_base == "machine") {
      // A gap of five reply timeouts without SYNC means the lockstep has stopped.
      timeline.emplace(static_cast<std::int64_t>(std::llround(cfg.timing.subinterval_s * 1e9)),
                       static_cast<std::int64_t>(std::llround(5.0 * cfg.runtime.lockstep_reply_timeout_s * 1e9)));
    }

    hal::can::SocketCanCaptureOptions options;
    options.receive_buffer_bytes = 8 << 20;  // room for seconds of traffic between drains
    auto opened = hal::can::SocketCanCapture::open(iface, options);
    if (!opened) {
      std::cerr << "excavator-bus-recorder: " << opened.error().message << '\n';
      return 5;
    }
    hal::can::SocketCanCapture capture = std::move(opened).value();
    const std::optional<std::uint64_t> rx_before = interface_rx_packets(iface);
    std::ofstream file(*out, std::ios::binary | std::ios::trunc);
    if (!file) {
      std::cerr << "excavator-bus-recorder: cannot write " << *out << '\n';
      return 4;
    }
    hal::os::install_stop_signals();

    std::string text;
    text.reserve(16 << 20);
    std::uint64_t frames = 0;
    std::uint64_t unwritable = 0;
    hal::can::CandumpLineBuffer line{};
    std::vector<hal::can::LoggedFrame> stamped;
    const auto write = [&](const hal::can::LoggedFrame& frame) {
      const auto formatted = hal::can::format_candump_log_line(frame, line);
      if (formatted) {
        text.append(formatted->data(), formatted->size());
        ++frames;
      } else {
        ++unwritable;  // outside what the log format can say (never seen from the kernel)
      }
    };
    const auto drain = [&](bool last) {
      hal::can::LoggedFrame frame;
      while (capture.receive(frame) == hal::can::CaptureStatus::frame) {
        if (timeline) {
          timeline->add(frame);
        } else {
          write(frame);
        }
      }
      if (timeline) {
        stamped.clear();
        timeline->take_ready(stamped, last);
        for (const hal::can::LoggedFrame& f : stamped) write(f);
      }
      if (text.size() > (12U << 20)) {  // flush a long recording before the buffer grows
        file.write(text.data(), static_cast<std::streamsize>(text.size()));
        text.clear();
      }
    };
    hal::os::MonotonicClock clock;
    const auto period_ns = static_cast<std::int64_t>(period_ms * 1e6);
    std::int64_t next = clock.now_ns();
    while (hal::os::g_stop_requested == 0) {
      next += period_ns;
      clock.sleep_until(next);
      drain(false);
    }
    drain(true);
    file.write(text.data(), static_cast<std::streamsize>(text.size()));
    file.close();
    if (!file) {
      std::cerr << "excavator-bus-recorder: cannot write " << *out << '\n';
      return 4;
    }
    const std::optional<std::uint64_t> rx_after = interface_rx_packets(iface);
    std::cerr << "excavator-bus-recorder: " << frames << " frames recorded to " << *out;
    if (rx_before && rx_after) std::cerr << " (" << iface << " received " << (*rx_after - *rx_before) << ")";
    if (time_base == "machine") std::cerr << ", stamped with the machine's time";
    if (!capture.fd_frames_enabled()) std::cerr << "; this kernel delivers no CAN FD frames";
    if (unwritable > 0) std::cerr << "; " << unwritable << " frames could not be written in the log format";
    if (capture.kernel_drops() > 0) {
      std::cerr << "; " << capture.kernel_drops() << " frames LOST (receive queue overflow): the log is incomplete\n";
      return 1;
    }
    std::cerr << '\n';
    return unwritable > 0 ? 1 : 0;
  });
}
