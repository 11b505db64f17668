#pragma once
/// The frames a node has packed but not yet put on the bus, in the order they were packed.
///
/// Both links queue what they send and hand the queue to the bus in one call at the points
/// their loops choose (CanBus::send_many: one sendmmsg(2) on SocketCAN). Where a system call is
/// expensive (user-mode Linux: 40–100 µs) one call per tick or per lockstep sample instead of
/// one per frame is most of what a loop costs. A full queue is sent early, never dropped.
/// Fixed capacity, no allocation.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can/can_bus.hpp"
#include "hal/link/frame_packing.hpp"

namespace hal::link {

class FrameSendQueue {
 public:
  /// Enough for the largest burst either node sends at once: a lockstep sample of the plant
  /// (10 sensor sets of 3 frames and a status frame), or the controller's command, status
  /// and up to 32 SYNC frames (docs/PROTOCOL.md, lockstep).
  static constexpr std::size_t kCapacity = 48;

  /// Packs `msg` with alive counter `counter` (see pack_frame: an unencodable message is
  /// counted in `counters` and not queued) behind the frames already queued; a full queue is
  /// sent first. O(1) apart from that send.
  template <typename Message>
  void push(can::CanBus& bus, const Message& msg, std::uint8_t& counter, SendCounters& counters) {
    if (queued_ == kCapacity) flush(bus, counters);
    if (pack_frame(msg, counter, frames_[queued_], counters)) ++queued_;
  }

  /// Sends every queued frame in one bus call and empties the queue; frames the bus refuses
  /// are counted in counters.bus_refused. No bus call when the queue is empty.
  void flush(can::CanBus& bus, SendCounters& counters);

  [[nodiscard]] std::size_t size() const { return queued_; }

 private:
  std::array<can::CanFrame, kCapacity> frames_{};
  std::size_t queued_ = 0;
};

}  // namespace hal::link
