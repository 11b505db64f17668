#pragma once
/// Turning one receiver's verdict on a frame into counters and a status-frame fault code,
/// the same way on both sides of the bus.
#include <cstdint>

#include "hal/io/node_state.hpp"
#include "hal/protocol/message_receiver.hpp"

namespace hal::link {

/// Why received frames were rejected, since start (saturating).
struct RejectionCounters {
  std::uint32_t bad_crc = 0;
  std::uint32_t bad_counter = 0;  ///< repeated (stale) or out-of-sequence alive counter
  std::uint32_t wrong_length = 0;
  std::uint32_t out_of_range = 0;
  std::uint32_t foreign_id = 0;  ///< an identifier this side does not expect
  std::uint32_t lost = 0;        ///< frames missing per alive-counter gaps (not a rejection)
  std::uint32_t total() const;
};

/// Adds one to a saturating counter.
void count(std::uint32_t& counter);
void add(std::uint32_t& counter, std::uint32_t amount);

/// What a frame's verdict means for the status frame: none when usable.
template <typename Message>
hal::io::FaultCode classify(const protocol::Received<Message>& r, RejectionCounters& rejections) {
  using hal::io::FaultCode;
  using protocol::E2eStatus;
  switch (r.e2e) {
    case E2eStatus::ok:
    case E2eStatus::initial: break;
    case E2eStatus::ok_some_lost: break;  // the gap is counted by the caller from the receiver's lost-frame counter
    case E2eStatus::repeated:
    case E2eStatus::wrong_sequence: count(rejections.bad_counter); return FaultCode::bad_counter;
    case E2eStatus::bad_crc: count(rejections.bad_crc); return FaultCode::bad_crc;
    case E2eStatus::wrong_length: count(rejections.wrong_length); return FaultCode::bad_crc;
  }
  if (!r.codec.ok()) {
    count(rejections.out_of_range);
    return FaultCode::value_out_of_range;
  }
  return FaultCode::none;
}

}  // namespace hal::link
