#pragma once
/// `excavator-trace monitor`: a live, decoded view of
/// a SocketCAN interface (like can-utils' cansniffer), through hal/can/linux's SocketCanCapture
/// (the recorder's receive path: every kind of frame, batched reads, the kernel's drop count)
/// and BusMonitor (the per-frame analysis of `decode`). Linux only.
#include <optional>
#include <ostream>
#include <string>

namespace excavator::trace {

struct MonitorOptions {
  std::string interface_name = "vcan0";
  /// End after this many seconds; nullopt: until SIGINT or SIGTERM.
  std::optional<double> duration_s;
  /// Seconds between two snapshots (and the window of the rates).
  double interval_s = 1.0;
  /// Redraw one table in place with ANSI escapes (stdout is a terminal and no duration was
  /// given); else a plain snapshot after the other.
  bool redraw_in_place = false;
};

/// Exit status of a monitor whose interface cannot be used as a CAN interface (missing, not
/// CAN, a kernel without CAN): bad input, as a wrong option.
inline constexpr int kMonitorExitNoInterface = 2;
/// Exit status when an existing CAN interface cannot be opened (down, a failing system call).
inline constexpr int kMonitorExitBusUnavailable = 5;

/// Shows the bus until the duration ends or a stop signal comes, then returns 0. Returns
/// kMonitorExitNoInterface or kMonitorExitBusUnavailable, with the reason and the remedy on
/// `errors`, when the interface cannot be opened. Throws std::runtime_error when `out`
/// cannot be written.
[[nodiscard]] int run_monitor(const MonitorOptions& options, std::ostream& out, std::ostream& errors);

}  // namespace excavator::trace
