// hal/protocol/e2e_receiver.cpp
#include "hal/protocol/e2e_receiver.hpp"

#include <cstdint>
#include <limits>

#include "hal/protocol/e2e_frame.hpp"

namespace hal::protocol {
namespace {

constexpr std::uint32_t kCounterMax = std::numeric_limits<std::uint32_t>::max();

constexpr void saturating_add(std::uint32_t& counter, std::uint32_t amount) noexcept {
  counter = (kCounterMax - counter < amount) ? kCounterMax : counter + amount;
}

constexpr std::uint32_t saturating_sum(std::uint32_t a, std::uint32_t b) noexcept {
  saturating_add(a, b);
  return a;
}

E2eReceiverConfig clamped(E2eReceiverConfig config) noexcept {
  if (config.dlc < kE2eMinimumDlc) {
    config.dlc = kE2eMinimumDlc;
  } else if (config.dlc > 8U) {
    config.dlc = 8U;
  }
  if (config.max_delta_counter < 1U) {
    config.max_delta_counter = 1U;
  } else if (config.max_delta_counter > kE2eCounterModulo - 1U) {
    config.max_delta_counter = static_cast<std::uint8_t>(kE2eCounterModulo - 1U);
  }
  return config;
}

}  // namespace

std::string_view to_string(E2eStatus status) noexcept {
  switch (status) {
    case E2eStatus::ok: return "ok";
    case E2eStatus::ok_some_lost: return "ok_some_lost";
    case E2eStatus::initial: return "initial";
    case E2eStatus::repeated: return "repeated";
    case E2eStatus::wrong_sequence: return "wrong_sequence";
    case E2eStatus::bad_crc: return "bad_crc";
    case E2eStatus::wrong_length: return "wrong_length";
  }
  return "unknown";
}

std::uint32_t E2eCounters::accepted() const noexcept {
  return saturating_sum(saturating_sum(ok, ok_some_lost), initial);
}

std::uint32_t E2eCounters::rejected() const noexcept {
  return saturating_sum(saturating_sum(repeated, wrong_sequence), saturating_sum(bad_crc, wrong_length));
}

E2eReceiver::E2eReceiver(const E2eReceiverConfig& config) noexcept : config_(clamped(config)) {}

bool E2eReceiver::timed_out(std::uint64_t now_ticks) const noexcept {
  if (!ever_accepted_) {
    return true;
  }
  return config_.timeout_ticks != 0U && now_ticks - last_accepted_ticks_ > config_.timeout_ticks;
}

void E2eReceiver::reset() noexcept {
  synchronised_ = false;
  counter_remembered_ = false;
}

E2eStatus E2eReceiver::check(std::span<const std::uint8_t> payload, std::uint64_t now_ticks) noexcept {
  if (payload.size() != config_.dlc) {
    saturating_add(counters_.wrong_length, 1U);
    return E2eStatus::wrong_length;
  }
  if (payload[kE2eCrcByte] != e2e_crc(config_.data_id, payload)) {
    saturating_add(counters_.bad_crc, 1U);
    return E2eStatus::bad_crc;
  }

  const std::uint8_t counter = e2e_counter(payload);
  if (!synchronised_ || timed_out(now_ticks)) {
    // Resynchronising after a timeout accepts any fresh counter, but never the frame that was
    // accepted last: a sender frozen on one frame must stay timed out, not be let in again
    // once per timeout period.
    if (counter_remembered_ && counter == last_counter_) {
      saturating_add(counters_.repeated, 1U);
      return E2eStatus::repeated;
    }
    synchronised_ = true;
    counter_remembered_ = true;
    ever_accepted_ = true;
    last_counter_ = counter;
    last_accepted_ticks_ = now_ticks;
    saturating_add(counters_.initial, 1U);
    return E2eStatus::initial;
  }

  const auto delta = static_cast<std::uint8_t>((counter + kE2eCounterModulo - last_counter_) & kE2eCounterMask);
  if (delta == 0U) {
    saturating_add(counters_.repeated, 1U);
    return E2eStatus::repeated;
  }
  if (delta > config_.max_delta_counter) {
    // Not adopted at once: a single out-of-sequence frame is far more often a stale replay
    // (or another node's old frame) than a sender that jumped, and adopting it would make the
    // genuine next frame look out of sequence too. A second frame that continues the
    // out-of-sequence one proves a real jump: the receiver then resynchronises on it.
    if (candidate_valid_ && counter == static_cast<std::uint8_t>((candidate_counter_ + 1U) & kE2eCounterMask)) {
      candidate_valid_ = false;
      last_counter_ = counter;
      last_accepted_ticks_ = now_ticks;
      saturating_add(counters_.initial, 1U);
      return E2eStatus::initial;
    }
    candidate_counter_ = counter;
    candidate_valid_ = true;
    saturating_add(counters_.wrong_sequence, 1U);
    return E2eStatus::wrong_sequence;
  }
  const std::uint32_t gap = delta - 1U;
  saturating_add(counters_.lost_frames, gap);
  last_counter_ = counter;
  candidate_valid_ = false;
  last_accepted_ticks_ = now_ticks;
  if (gap == 0U) {
    saturating_add(counters_.ok, 1U);
    return E2eStatus::ok;
  }
  saturating_add(counters_.ok_some_lost, 1U);
  return E2eStatus::ok_some_lost;
}

}  // namespace hal::protocol
