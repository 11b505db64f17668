// excavator-trace monitor: the bus live, table by table. The receive path is the recorder's
// (SocketCanCapture: batched recvmmsg, every frame kind, the kernel's drop count), drained every
// few milliseconds rather than woken per frame: under user-mode Linux a system call costs about
// 0.1 ms, and a wake-up per frame at a dig's 4 frames per millisecond would take the CPU from
// the nodes being watched (the reason excavator-bus-recorder exists, tools/bus_recorder/main.cpp).
#include "tools/excavator_trace/monitor_command.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "hal/can/linux/socket_can_capture.hpp"
#include "hal/os/monotonic_clock.hpp"
#include "hal/os/stop_signal.hpp"
#include "tools/excavator_trace/bus_monitor.hpp"

namespace excavator::trace {
namespace {

using Code = hal::can::SocketCanOpenError::Code;

constexpr std::int64_t kDrainPeriodNs = 10'000'000;  // 10 ms: 40 frames of a dig, well within the queue
constexpr int kReceiveBufferBytes = 8 << 20;         // seconds of a dig's traffic, as the recorder's
constexpr std::string_view kHideCursor = "\x1b[?25l";
constexpr std::string_view kShowCursor = "\x1b[?25h";
constexpr std::string_view kClearScreen = "\x1b[2J";
constexpr std::string_view kCursorHome = "\x1b[H";
constexpr std::string_view kClearToLineEnd = "\x1b[K";
constexpr std::string_view kClearBelow = "\x1b[J";

/// The message for an interface that cannot be opened, and the exit status it means.
int report_open_failure(const MonitorOptions& options, const hal::can::SocketCanOpenError& error,
                        std::ostream& errors) {
  const std::string& iface = options.interface_name;
  switch (error.code) {
    case Code::no_such_interface:
      errors << "excavator-trace: " << iface
             << ": no such CAN interface; inside tools/vcan-sandbox vcan0 exists (tools/vcan-sandbox -- tools/trace "
                "monitor), or create it as root: ip link add dev "
             << iface << " type vcan && ip link set up " << iface << '\n';
      return kMonitorExitNoInterface;
    case Code::no_can_support:
    case Code::no_raw_can_support:
      errors << "excavator-trace: " << iface
             << ": no such CAN interface: this kernel has no CAN sockets at all; inside tools/vcan-sandbox vcan0 "
                "exists (tools/vcan-sandbox -- tools/trace monitor) ("
             << error.message << ")\n";
      return kMonitorExitNoInterface;
    case Code::invalid_interface_name:
    case Code::not_a_can_interface:
      errors << "excavator-trace: " << iface << ": " << error.message << '\n';
      return kMonitorExitNoInterface;
    case Code::interface_down:
    case Code::system_error: break;
  }
  errors << "excavator-trace: " << error.message << '\n';
  return kMonitorExitBusUnavailable;
}

void check_written(std::ostream& out) {
  out.flush();
  if (!out) throw std::runtime_error("cannot write the output");
}

}  // namespace

int run_monitor(const MonitorOptions& options, std::ostream& out, std::ostream& errors) {
  hal::can::SocketCanCaptureOptions capture_options;
  capture_options.receive_buffer_bytes = kReceiveBufferBytes;
  auto opened = hal::can::SocketCanCapture::open(options.interface_name, capture_options);
  if (!opened) return report_open_failure(options, opened.error(), errors);
  hal::can::SocketCanCapture capture = std::move(opened).value();
  hal::os::install_stop_signals();

  BusMonitor monitor;
  hal::os::MonotonicClock clock;
  const auto interval_ns = static_cast<std::int64_t>(options.interval_s * 1e9);
  const std::int64_t start_ns = clock.now_ns();
  const std::int64_t end_ns = options.duration_s ? start_ns + static_cast<std::int64_t>(*options.duration_s * 1e9)
                                                 : std::numeric_limits<std::int64_t>::max();
  const std::string line_end = options.redraw_in_place ? std::string(kClearToLineEnd) + "\n" : std::string("\n");
  std::int64_t last_snapshot_ns = start_ns;
  std::int64_t next_snapshot_ns = start_ns + interval_ns;
  bool receive_error_reported = false;

  const auto snapshot = [&](std::int64_t now_ns) {
    if (options.redraw_in_place) out << kCursorHome;
    monitor.write_snapshot(out, options.interface_name, static_cast<double>(now_ns - start_ns) * 1e-9,
                           static_cast<double>(now_ns - last_snapshot_ns) * 1e-9,
                           MonitorCaptureCounts{capture.kernel_drops(), capture.fd_frames_enabled()}, line_end);
    out << (options.redraw_in_place ? kClearBelow : std::string_view("\n"));  // plain: a blank line after each
    check_written(out);
    last_snapshot_ns = now_ns;
  };

  if (options.redraw_in_place) {
    out << kHideCursor << kClearScreen;
    snapshot(start_ns);
  }
  std::int64_t wake_ns = start_ns;
  while (true) {
    wake_ns = std::min({wake_ns + kDrainPeriodNs, next_snapshot_ns, end_ns});
    clock.sleep_until(wake_ns);
    hal::can::LoggedFrame frame;
    hal::can::CaptureStatus status;
    while ((status = capture.receive(frame)) == hal::can::CaptureStatus::frame) monitor.add(frame);
    if (status == hal::can::CaptureStatus::error && !receive_error_reported) {
      errors << "excavator-trace: receiving from " << options.interface_name
             << " failed: " << std::strerror(capture.last_os_error()) << " (the monitor goes on)\n";
      receive_error_reported = true;
    }
    const std::int64_t now_ns = clock.now_ns();
    const bool stop = hal::os::g_stop_requested != 0 || now_ns >= end_ns;
    if (now_ns >= next_snapshot_ns || stop) {
      snapshot(now_ns);
      while (next_snapshot_ns <= now_ns) next_snapshot_ns += interval_ns;
    }
    if (stop) break;
  }
  if (options.redraw_in_place) {
    out << kShowCursor;
    check_written(out);
  }
  return 0;
}

}  // namespace excavator::trace
