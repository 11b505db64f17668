// excavator-bus-recorder: records every frame on a CAN interface to a file in the can-utils
// candump log format ("(1700000000.000000) vcan0 123#DEADBEEF", what `candump -L` writes and
// canplayer reads), until SIGINT or SIGTERM.
//
// Why not candump itself: candump makes two system calls per frame. Where system calls are
// expensive (user-mode Linux, about 0.1 ms each) that alone takes most of a CPU at the
// 4 frames per millisecond of a dig and starves the processes it records. This recorder
// wakes every few milliseconds and drains the queue in batches (recvmmsg), formatting with
// hal::can::CandumpLogWriter: the same lines, a few system calls per wake-up. A frame the
// kernel dropped because the queue overflowed is counted, reported and makes the exit status 1.
#include <array>
#include <fstream>
#include <iostream>
#include <string>

#include "firmware/program/program_main.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/can/linux/socket_can_bus.hpp"
#include "hal/os/monotonic_clock.hpp"
#include "hal/os/stop_signal.hpp"

namespace {

constexpr const char* kUsage = R"(usage: excavator-bus-recorder --out FILE [--can IFACE] [--period-ms MS]

Records every standard CAN frame on IFACE (default vcan0) to FILE in the candump log format
(as `candump -L`), until SIGINT or SIGTERM; then writes FILE and prints how many frames it holds.

options:
  --out FILE       the log to write (replaced)
  --can IFACE      CAN interface (default vcan0)
  --period-ms MS   how often the receive queue is drained (default 5)
  --help           this text
  --version        the version and the git revision this program was built from

exit codes: 0 recorded; 1 frames were lost (queue overflow; the log is incomplete);
            2 bad option; 4 FILE cannot be written; 5 the interface cannot be opened.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace excavator;
  const program::ProgramInfo info{"excavator-bus-recorder", kUsage, {"out", "can", "period-ms"}, {}};
  return program::run_program(info, argc, argv, [](const program::CommandLine& cli) {
    if (!cli.positional().empty()) throw program::UsageError("unexpected argument '" + cli.positional().front() + "'");
    const auto out = cli.value("out");
    if (!out) throw program::UsageError("--out FILE is required");
    const double period_ms = cli.number("period-ms").value_or(5.0);
    if (!(period_ms > 0.0 && period_ms <= 1000.0)) throw program::UsageError("--period-ms must be in (0, 1000]");
    const std::string iface = cli.value_or("can", "vcan0");

    hal::can::SocketCanOptions options;
    options.receive_buffer_bytes = 8 << 20;  // room for seconds of traffic between drains
    auto opened = hal::can::SocketCanBus::open(iface, hal::can::IdFilter::all(), options);
    if (!opened) {
      std::cerr << "excavator-bus-recorder: " << opened.error().message << '\n';
      return 5;
    }
    hal::can::SocketCanBus bus = std::move(opened).value();
    auto writer = hal::can::CandumpLogWriter::for_interface(iface);
    if (!writer) throw program::UsageError("bad interface name '" + iface + "'");
    std::ofstream file(*out, std::ios::binary | std::ios::trunc);
    if (!file) {
      std::cerr << "excavator-bus-recorder: cannot write " << *out << '\n';
      return 4;
    }
    hal::os::install_stop_signals();

    std::string text;
    text.reserve(16 << 20);
    std::uint64_t frames = 0;
    hal::os::MonotonicClock clock;
    const auto period_ns = static_cast<std::int64_t>(period_ms * 1e6);
    hal::can::CandumpLogWriter::LineBuffer line{};
    const auto drain = [&] {
      hal::can::CanFrame frame;
      while (bus.receive(frame) == hal::can::ReceiveStatus::frame) {
        const auto formatted = writer->format(frame, line);
        if (formatted) {
          text.append(formatted->data(), formatted->size());
          ++frames;
        }
      }
      if (text.size() > (12U << 20)) {  // flush a long recording before the buffer grows
        file.write(text.data(), static_cast<std::streamsize>(text.size()));
        text.clear();
      }
    };
    std::int64_t next = clock.now_ns();
    while (hal::os::g_stop_requested == 0) {
      next += period_ns;
      clock.sleep_until(next);
      drain();
    }
    drain();
    file.write(text.data(), static_cast<std::streamsize>(text.size()));
    file.close();
    if (!file) {
      std::cerr << "excavator-bus-recorder: cannot write " << *out << '\n';
      return 4;
    }
    const hal::can::BusHealth health = bus.health();
    std::cerr << "excavator-bus-recorder: " << frames << " frames recorded to " << *out;
    if (health.rx_overflows > 0) {
      std::cerr << "; " << health.rx_overflows << " frames LOST (receive queue overflow): the log is incomplete\n";
      return 1;
    }
    std::cerr << '\n';
    return 0;
  });
}
