#include "hal/can/scripted_bus.hpp"

#include <algorithm>

namespace hal::can {

ScriptedBus::ScriptedBus(const IdFilter& filter, std::size_t sent_capacity_frames) : filter_(filter) {
  sent_.reserve(sent_capacity_frames);
}

void ScriptedBus::script(const CanFrame& frame, std::uint64_t after_sent_frames, std::int64_t not_before_ns) {
  script_.push_back({frame, after_sent_frames, not_before_ns});
}

void ScriptedBus::set_time_ns(std::int64_t now_ns) noexcept { now_ns_ = std::max(now_ns_, now_ns); }

SendStatus ScriptedBus::send(const CanFrame& frame) noexcept {
  if (!frame.is_valid()) {
    ++health_.tx_dropped;
    return SendStatus::invalid_frame;
  }
  if (sent_.size() == sent_.capacity()) {  // never grows: no allocation while the node runs
    ++health_.tx_dropped;
    return SendStatus::tx_buffer_full;
  }
  CanFrame stamped = frame;
  stamped.timestamp_ns = now_ns_;
  sent_.push_back(stamped);
  ++health_.frames_sent;
  return SendStatus::ok;
}

bool ScriptedBus::next_is_released() noexcept {
  while (next_ < script_.size() && !filter_.accepts(script_[next_].frame.id)) ++next_;
  if (next_ == script_.size()) return false;
  const ScriptedFrame& s = script_[next_];
  return sent_.size() >= s.after_sent_frames && now_ns_ >= s.not_before_ns;
}

ReceiveStatus ScriptedBus::receive(CanFrame& frame) noexcept {
  if (!next_is_released()) return ReceiveStatus::empty;
  frame = script_[next_++].frame;
  frame.timestamp_ns = now_ns_;
  record_data_frame_received(health_);
  return ReceiveStatus::frame;
}

WaitStatus ScriptedBus::wait_readable(std::int64_t timeout_ns) noexcept {
  if (next_is_released()) return WaitStatus::readable;
  if (next_ < script_.size()) {
    const ScriptedFrame& s = script_[next_];
    // Released by time alone, within the wait: the clock moves to it.
    if (sent_.size() >= s.after_sent_frames && (timeout_ns < 0 || s.not_before_ns - now_ns_ <= timeout_ns)) {
      now_ns_ = std::max(now_ns_, s.not_before_ns);
      return WaitStatus::readable;
    }
  }
  if (timeout_ns > 0) now_ns_ += timeout_ns;
  return WaitStatus::timeout;
}

}  // namespace hal::can
