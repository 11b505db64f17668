#pragma once
/// The whole receive path of one message ID in one call.
///
/// MessageReceiver<Message> = an E2eReceiver configured from the generated message constants
/// (data ID, DLC) followed by the generated unpack<Message>(): length, CRC over data ID and
/// payload, alive counter, timeout, then the DBC range check of every signal. Every outcome is
/// counted. The caller owns one instance per received ID (no heap); receive() is O(DLC),
/// allocation-free and never throws. Time is whatever monotonic tick the caller passes in
/// (subinterval index, or microseconds): nothing here reads a clock.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>

#include "hal/protocol/codec_result.hpp"
#include "hal/protocol/e2e_receiver.hpp"

namespace hal::protocol {

/// A message type of the generated codec (hal/protocol/excavator_messages.hpp).
template <typename Message>
concept GeneratedMessage = requires(std::span<const std::uint8_t> payload) {
  { Message::kId } -> std::convertible_to<std::uint32_t>;
  { Message::kDlc } -> std::convertible_to<std::size_t>;
  { Message::kE2eDataId } -> std::convertible_to<std::uint16_t>;
  { unpack_payload(std::type_identity<Message>{}, payload) } -> std::same_as<Unpacked<Message>>;
};

/// Result of MessageReceiver::receive().
template <typename Message>
struct Received {
  /// E2E verdict; the payload was decoded only if is_accepted(e2e).
  E2eStatus e2e = E2eStatus::wrong_length;
  /// Range check of the decoded values (ok when the payload was not decoded).
  CodecResult codec{};
  /// Decoded values; default-constructed when not decoded.
  Message msg{};

  /// True if `msg` may be used: E2E accepted it and every value is within its DBC limits.
  /// Anything else is a rejected frame, and for the control loop a fault (docs/PROTOCOL.md).
  [[nodiscard]] constexpr bool usable() const noexcept { return is_accepted(e2e) && codec.ok(); }
};

template <GeneratedMessage Message>
class MessageReceiver {
 public:
  /// `max_delta_counter` (1..15; 1 tolerates no lost frame) and `timeout_ticks` (0: none) as
  /// in E2eReceiverConfig. O(1).
  MessageReceiver(std::uint8_t max_delta_counter, std::uint64_t timeout_ticks) noexcept
      : e2e_(E2eReceiverConfig{Message::kE2eDataId, Message::kDlc, max_delta_counter, timeout_ticks}) {}

  /// Checks and decodes one received payload at time `now_ticks`. O(DLC); no allocation.
  /// A frame that passes E2E but fails the range check still counts as a sign of life for the
  /// timeout (its sender is alive and counting); it is counted in out_of_range_frames().
  [[nodiscard]] Received<Message> receive(std::span<const std::uint8_t> payload, std::uint64_t now_ticks) noexcept {
    Received<Message> received{};
    received.e2e = e2e_.check(payload, now_ticks);
    if (!is_accepted(received.e2e)) {
      return received;
    }
    const Unpacked<Message> decoded = unpack<Message>(payload);
    received.codec = decoded.result;
    received.msg = decoded.msg;
    if (!decoded.ok() && out_of_range_frames_ != std::numeric_limits<std::uint32_t>::max()) {
      ++out_of_range_frames_;
    }
    return received;
  }

  /// True before the first accepted frame and when the last one is more than timeout_ticks
  /// old. Call it every tick: a silent sender produces no receive() call. O(1).
  [[nodiscard]] bool timed_out(std::uint64_t now_ticks) const noexcept { return e2e_.timed_out(now_ticks); }

  /// Next good frame is accepted as `initial`; counters are kept. O(1).
  void reset() noexcept { e2e_.reset(); }

  [[nodiscard]] const E2eCounters& e2e_counters() const noexcept { return e2e_.counters(); }
  /// Frames E2E accepted whose values failed the DBC range check (saturating).
  [[nodiscard]] std::uint32_t out_of_range_frames() const noexcept { return out_of_range_frames_; }
  /// Every frame not usable: E2E rejections plus out-of-range frames (saturating). O(1).
  [[nodiscard]] std::uint32_t rejected_frames() const noexcept {
    const std::uint32_t e2e_rejected = e2e_.counters().rejected();
    const std::uint32_t headroom = std::numeric_limits<std::uint32_t>::max() - e2e_rejected;
    return out_of_range_frames_ > headroom ? std::numeric_limits<std::uint32_t>::max()
                                           : e2e_rejected + out_of_range_frames_;
  }
  [[nodiscard]] const E2eReceiver& e2e() const noexcept { return e2e_; }

 private:
  E2eReceiver e2e_;
  std::uint32_t out_of_range_frames_ = 0;
};

}  // namespace hal::protocol
