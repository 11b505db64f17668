#pragma once
/// Per-message receiver-side E2E check (CRC, alive counter,
/// timeout resync) with saturating outcome counters.
///
/// One E2eReceiver per received message ID. The caller owns it (no heap); check() is O(DLC),
/// allocation-free and never throws, so it runs in the receive path of the 1 ms loop. Time is
/// whatever monotonic tick the caller passes in (microseconds, or the lockstep subinterval
/// index): the receiver never reads a clock, so lockstep runs stay deterministic.
///
/// Decision table of check(), in order (delta = (counter - last accepted counter) mod 16):
///   payload size != DLC                                  -> wrong_length    rejected
///   CRC mismatch                                         -> bad_crc         rejected
///   not synchronised (start, reset(), or timeout elapsed)-> initial         accepted, resync
///     ... except after a timeout: the last accepted counter again -> repeated, rejected
///   delta == 0                                           -> repeated        rejected (stale)
///   delta == 1                                           -> ok              accepted
///   2 <= delta <= max_delta_counter                      -> ok_some_lost    accepted, delta-1 lost
///   delta > max_delta_counter                            -> wrong_sequence  rejected; not adopted,
///                                                          but remembered: a next frame that
///                                                          continues *it* (a sender that really
///                                                          jumped) resyncs -> initial, accepted.
///                                                          A stale replay thus costs no genuine
///                                                          frame: the next genuine one is ok.
/// Rejections never refresh the timeout, so a sender that repeats one frame forever, or
/// whose frames all fail the CRC, times out like a silent one and stays timed out. A sender
/// whose every frame jumps the counter (wrong_sequence) gets one frame accepted per timeout
/// period, as `initial`: its data is fresh, and the caller's fault logic sees the rejections.
///
/// Relation to AUTOSAR E2E profile 1: same checks and status names, but counter modulo 16
/// (see e2e_frame.hpp), no SyncCounter (one in-sequence frame after a wrong sequence suffices;
/// the caller's fault debouncing decides what a burst of rejections means) and an explicit
/// tick-based timeout instead of the NoNewOrRepeatedData counter.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace hal::protocol {

/// Outcome of one E2eReceiver::check().
enum class E2eStatus : std::uint8_t {
  ok = 0,              ///< Counter advanced by exactly 1. Accepted.
  ok_some_lost = 1,    ///< Counter advanced by 2..max_delta_counter. Accepted; gap counted lost.
  initial = 2,         ///< First good frame since start, reset() or timeout. Accepted; resync.
  repeated = 3,        ///< Same counter as the last accepted frame: stale data. Rejected.
  wrong_sequence = 4,  ///< Counter jumped by more than max_delta_counter. Rejected.
  bad_crc = 5,         ///< CRC mismatch: corrupted, or sent with another data ID. Rejected.
  wrong_length = 6,    ///< Payload length differs from the configured DLC. Rejected.
};

/// True for the outcomes whose payload may be used (ok, ok_some_lost, initial).
[[nodiscard]] constexpr bool is_accepted(E2eStatus status) noexcept {
  return status == E2eStatus::ok || status == E2eStatus::ok_some_lost || status == E2eStatus::initial;
}

/// Short stable name of a status ("ok", "bad_crc", ...), for logs and summaries.
[[nodiscard]] std::string_view to_string(E2eStatus status) noexcept;

/// How often each outcome occurred since construction. Every counter saturates at
/// UINT32_MAX instead of wrapping, so a summary never under-reports.
struct E2eCounters {
  std::uint32_t ok = 0;
  std::uint32_t ok_some_lost = 0;
  std::uint32_t initial = 0;
  std::uint32_t repeated = 0;
  std::uint32_t wrong_sequence = 0;
  std::uint32_t bad_crc = 0;
  std::uint32_t wrong_length = 0;
  /// Frames missed according to counter gaps (delta - 1 per gap; a lower bound when the gap
  /// was longer than 15 frames, which the timeout is meant to catch first).
  std::uint32_t lost_frames = 0;

  /// Accepted frames (ok + ok_some_lost + initial), saturating. O(1).
  [[nodiscard]] std::uint32_t accepted() const noexcept;
  /// Rejected frames (repeated + wrong_sequence + bad_crc + wrong_length), saturating. O(1).
  [[nodiscard]] std::uint32_t rejected() const noexcept;
};

/// Static configuration of one receiver; normally built from the generated message
/// constants, e.g. {Msg::kE2eDataId, Msg::kDlc, 1, 3 * Msg::kCycleTime_ms * 1000}.
struct E2eReceiverConfig {
  std::uint16_t data_id = 0;
  /// Expected payload length, kE2eMinimumDlc..8.
  std::size_t dlc = 8;
  /// Largest accepted counter step, 1..15; 1 accepts no lost frame.
  std::uint8_t max_delta_counter = 1;
  /// More than this many ticks without an accepted frame -> the next good frame resyncs and
  /// timed_out() is true. Keep it below 16 cycles so a counter wrap cannot alias a gap.
  /// 0 disables the timeout.
  std::uint64_t timeout_ticks = 0;
};

/// True if `config` is within the documented ranges. Use it in a static_assert; the
/// constructor clamps out-of-range fields instead of failing.
[[nodiscard]] constexpr bool is_valid(const E2eReceiverConfig& config) noexcept {
  return config.dlc >= 2U && config.dlc <= 8U && config.max_delta_counter >= 1U && config.max_delta_counter <= 15U;
}

class E2eReceiver {
 public:
  /// O(1). Out-of-range fields are clamped (dlc to 2..8, max_delta_counter to 1..15).
  explicit E2eReceiver(const E2eReceiverConfig& config) noexcept;

  /// Checks one received payload at time `now_ticks`, updates the sequence state and the
  /// counters; see the decision table at the top of this file. O(DLC); no allocation; never
  /// throws. The payload is only read; decode it (generated unpack()) only if
  /// is_accepted() holds for the returned status.
  [[nodiscard]] E2eStatus check(std::span<const std::uint8_t> payload, std::uint64_t now_ticks) noexcept;

  /// True if no frame was accepted yet, or the last one is more than timeout_ticks old
  /// (never true after a first frame when the timeout is disabled). O(1).
  [[nodiscard]] bool timed_out(std::uint64_t now_ticks) const noexcept;

  /// Forgets the sequence state, the last counter included, so that the next good frame is
  /// accepted as `initial` whatever its counter. Outcome counters are kept. O(1).
  void reset() noexcept;

  [[nodiscard]] const E2eCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const E2eReceiverConfig& config() const noexcept { return config_; }
  /// Counter of the last accepted frame; 0 before any.
  [[nodiscard]] std::uint8_t last_counter() const noexcept { return last_counter_; }
  [[nodiscard]] bool synchronised() const noexcept { return synchronised_; }

 private:
  E2eReceiverConfig config_;
  E2eCounters counters_{};
  std::uint64_t last_accepted_ticks_ = 0;
  std::uint8_t last_counter_ = 0;
  bool synchronised_ = false;
  bool ever_accepted_ = false;
  /// last_counter_ holds a counter seen since start or reset() (not just the initial 0).
  bool counter_remembered_ = false;
  /// The last out-of-sequence counter, for the resynchronisation rule above.
  std::uint8_t candidate_counter_ = 0;
  bool candidate_valid_ = false;
};

}  // namespace hal::protocol
