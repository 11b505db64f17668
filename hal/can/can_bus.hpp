#pragma once
/// The bus as the firmware and the plant simulator see it.
///
/// Two calls carry the traffic: send() puts one frame out without waiting, receive() hands out
/// one queued frame without waiting and is called until it reports `empty` on every tick
/// (non-blocking reads, drained each tick); a lockstep node waits for its peer with
/// wait_readable(). Which identifiers arrive is fixed when the
/// backend is built (IdFilter). Backends: SocketCanBus (hal/can/linux/socket_can_bus.hpp) and
/// VirtualBusEndpoint (hal/can/virtual_bus.hpp); FaultInjectingBus wraps either for tests.
///
/// Contract of every backend: send() and receive() allocate nothing, never block and never
/// throw; every frame refused or lost is counted in health(). One thread uses a bus object at a
/// time unless the backend says otherwise.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/can/bus_health.hpp"
#include "hal/can/can_frame.hpp"

namespace hal::can {

/// Longest network interface name Linux allows (IFNAMSIZ - 1): "vcan0", "can0", ….
inline constexpr std::size_t kMaxInterfaceNameLength = 15;

enum class SendStatus : std::uint8_t {
  ok,              ///< the frame is on its way (handed to the kernel / delivered to the bus)
  tx_buffer_full,  ///< transmit queue full; frame not sent (counted in tx_dropped), try next tick
  bus_off,         ///< the controller is bus-off; frame not sent
  interface_down,  ///< the network interface is down; frame not sent
  invalid_frame,   ///< id above 0x7FF or dlc above 8; frame not sent
  error,           ///< any other failure; health().last_os_error says which
};

enum class ReceiveStatus : std::uint8_t {
  frame,  ///< one frame was written to the caller's CanFrame
  empty,  ///< nothing queued: the tick's draining is done
  error,  ///< the backend failed (counted in receive_errors); the CanFrame is unchanged
};

enum class WaitStatus : std::uint8_t {
  readable,     ///< receive() has something to hand out
  timeout,      ///< nothing arrived within the timeout
  error,        ///< the wait itself failed
  unsupported,  ///< this backend cannot wait (the default of CanBus::wait_readable)
};

class CanBus {
 public:
  virtual ~CanBus() = default;

  /// Puts `frame` out (its timestamp is ignored). Never blocks; O(1) apart from the system
  /// call or the virtual bus's delivery to its endpoints; no allocation.
  [[nodiscard]] virtual SendStatus send(const CanFrame& frame) noexcept = 0;

  /// Puts several frames out in order; stops at the first that is not sent (its reason is
  /// in health()) and returns how many were. The default sends one by one; a backend may do
  /// it in one system call. No allocation.
  [[nodiscard]] virtual std::size_t send_many(std::span<const CanFrame> frames) noexcept {
    std::size_t sent = 0;
    for (const CanFrame& f : frames) {
      if (send(f) != SendStatus::ok) break;
      ++sent;
    }
    return sent;
  }
  /// Hands out the oldest queued data frame that passed the filter, with its receive
  /// timestamp. Error frames met on the way are accounted in health() and not handed out.
  /// Never blocks; no allocation.
  [[nodiscard]] virtual ReceiveStatus receive(CanFrame& frame) noexcept = 0;

  /// Waits until receive() has something, at most `timeout_ns` of real time (0 only polls,
  /// a negative value waits without limit). For the lockstep nodes, which have nothing to do
  /// until the peer answers (the plant until the next SYNC burst, the controller until the
  /// plant's sensor sets); never in the real-time loops, which are paced by their timers. A
  /// backend may fetch the frames in the wait itself, so that the receive() calls after it
  /// cost nothing more (SocketCanBus does: one system call for the wait and the receive);
  /// `readable` may then also mean that only error frames came, and receive() reports `empty`.
  [[nodiscard]] virtual WaitStatus wait_readable(std::int64_t timeout_ns) noexcept {
    static_cast<void>(timeout_ns);
    return WaitStatus::unsupported;
  }

  /// A copy of the counters, consistent at the moment of the call. O(1); no allocation.
  [[nodiscard]] virtual BusHealth health() const noexcept = 0;

 protected:
  CanBus() = default;
  CanBus(const CanBus&) = default;
  CanBus(CanBus&&) = default;
  CanBus& operator=(const CanBus&) = default;
  CanBus& operator=(CanBus&&) = default;
};

/// Lower-case names, for logs and test messages ("tx_buffer_full", …).
[[nodiscard]] std::string_view to_string(SendStatus status) noexcept;
[[nodiscard]] std::string_view to_string(ReceiveStatus status) noexcept;
[[nodiscard]] std::string_view to_string(WaitStatus status) noexcept;

}  // namespace hal::can
