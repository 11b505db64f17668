#pragma once
/// The counters every bus backend keeps, cheap enough to read each tick
/// (PX4-style perf counters). Nothing a backend loses or refuses goes uncounted.
#include <cstdint>

#include "hal/can/error_frame.hpp"

namespace hal::can {

/// Error frames seen, by class. One frame can carry several classes, so the classes can add
/// up to more than `total`.
struct ErrorFrameCounts {
  std::uint64_t total = 0;
  std::uint64_t tx_timeout = 0;
  std::uint64_t lost_arbitration = 0;
  std::uint64_t controller_problem = 0;  ///< any kController frame (overflow, warning, passive…)
  std::uint64_t error_passive = 0;       ///< kController frames reporting RX or TX error-passive
  std::uint64_t protocol_violation = 0;
  std::uint64_t transceiver = 0;
  std::uint64_t no_ack = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t bus_error = 0;
  std::uint64_t restarted = 0;

  friend bool operator==(const ErrorFrameCounts&, const ErrorFrameCounts&) = default;
};

struct BusHealth {
  std::uint64_t frames_sent = 0;      ///< accepted by send()
  std::uint64_t frames_received = 0;  ///< data frames handed out by receive()
  std::uint64_t tx_dropped = 0;       ///< send() calls that did not put the frame out, any reason
  /// Frames lost because this receiver's queue was full. SocketCanBus learns of the kernel's
  /// drops with the next frame queued after them (SO_RXQ_OVFL), so the count can lag.
  std::uint64_t rx_overflows = 0;
  std::uint64_t receive_errors = 0;  ///< receive() calls that failed (not "empty")
  /// Frames that reached the receiver but are not ours to deliver: extended, remote or CAN FD
  /// frames, identifiers outside the filter. Zero while the kernel filters (SocketCanBus with
  /// more than 512 accepted identifiers filters in user space and counts the rest here).
  std::uint64_t frames_ignored = 0;
  ErrorFrameCounts error_frames;
  /// Set by a bus-off error frame; cleared by a restarted or back-to-active frame, or by a
  /// received data frame (a bus-off controller takes no part in the bus, so it receives nothing).
  bool bus_off = false;
  /// Set by an RX or TX error-passive report; cleared by a restarted or back-to-active frame.
  bool error_passive = false;
  /// Last error counters the controller reported (kErrorCounters frames); 0 until then.
  std::uint8_t tx_error_counter = 0;
  std::uint8_t rx_error_counter = 0;
  /// errno of the last failed system call (SocketCanBus), 0 if none.
  int last_os_error = 0;

  friend bool operator==(const BusHealth&, const BusHealth&) = default;
};

/// Accounts one error frame in `health`: counts each class it carries and updates the
/// bus_off / error_passive flags and the error counters. O(1); no allocation.
void record_error_frame(const CanErrorFrame& frame, BusHealth& health) noexcept;

/// Accounts one data frame handed to the caller (frames_received, and proof that the
/// controller takes part in the bus again: bus_off is cleared).
void record_data_frame_received(BusHealth& health) noexcept;

}  // namespace hal::can
