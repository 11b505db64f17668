#pragma once
/// A CanBus decorator that loses, corrupts or refuses frames
/// on command, so tests can prove how the firmware and the plant react to a bad bus (a missing
/// sensor frame, a wrong CRC, a full transmit queue) over either backend.
///
/// Faults are armed by count and used up by the frames that pass: "drop the next 3 frames sent".
/// Not synchronised: arm faults from the thread that uses the bus. No allocation.
#include <cstddef>
#include <cstdint>

#include "hal/can/can_bus.hpp"

namespace hal::can {

class FaultInjectingBus final : public CanBus {
 public:
  /// Counts of the faults applied so far.
  struct InjectedFaults {
    std::uint64_t sent_dropped = 0;
    std::uint64_t received_dropped = 0;
    std::uint64_t sent_corrupted = 0;
    std::uint64_t received_corrupted = 0;
    std::uint64_t sends_failed = 0;
    friend bool operator==(const InjectedFaults&, const InjectedFaults&) = default;
  };

  /// `inner` must outlive this decorator.
  explicit FaultInjectingBus(CanBus& inner) noexcept : inner_(inner) {}

  /// The next `count` frames passed to send() are lost on the wire: send() says ok (a sender
  /// cannot know), the frames never reach the inner bus.
  void drop_next_sent(std::uint32_t count) noexcept { sent_to_drop_ += count; }
  /// The next `count` frames the inner bus hands out are discarded before the caller sees them.
  void drop_next_received(std::uint32_t count) noexcept { received_to_drop_ += count; }
  /// The next `count` sent frames whose payload has byte `byte_index` get that byte XORed with
  /// `xor_mask` (frames too short to have the byte pass unchanged and do not use up the fault).
  void corrupt_next_sent(std::size_t byte_index, std::uint8_t xor_mask, std::uint32_t count = 1) noexcept;
  /// The same for the frames handed out by receive().
  void corrupt_next_received(std::size_t byte_index, std::uint8_t xor_mask, std::uint32_t count = 1) noexcept;
  /// The next `count` send() calls return `status` without sending (e.g. tx_buffer_full).
  void fail_next_sends(std::uint32_t count, SendStatus status) noexcept;

  [[nodiscard]] SendStatus send(const CanFrame& frame) noexcept override;
  [[nodiscard]] ReceiveStatus receive(CanFrame& frame) noexcept override;
  [[nodiscard]] WaitStatus wait_readable(std::int64_t timeout_ns) noexcept override {
    return inner_.wait_readable(timeout_ns);
  }
  /// The inner bus's counters as this node would have kept them: frames lost on the wire
  /// count as sent, refused sends as tx_dropped, discarded receptions as not received.
  [[nodiscard]] BusHealth health() const noexcept override;

  [[nodiscard]] const InjectedFaults& injected() const noexcept { return injected_; }

 private:
  struct Corruption {
    std::size_t byte_index = 0;
    std::uint8_t xor_mask = 0;
    std::uint32_t remaining = 0;
    /// Applies to `frame` if armed and the frame is long enough; true when it did.
    bool apply(CanFrame& frame) noexcept;
  };

  CanBus& inner_;
  std::uint32_t sent_to_drop_ = 0;
  std::uint32_t received_to_drop_ = 0;
  Corruption sent_corruption_;
  Corruption received_corruption_;
  std::uint32_t sends_to_fail_ = 0;
  SendStatus failed_send_status_ = SendStatus::tx_buffer_full;
  InjectedFaults injected_;
};

}  // namespace hal::can
