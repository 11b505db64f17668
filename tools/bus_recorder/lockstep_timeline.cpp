#include "tools/bus_recorder/lockstep_timeline.hpp"

#include <algorithm>

#include "hal/protocol/e2e_frame.hpp"
#include "hal/protocol/excavator_messages.hpp"

namespace excavator::tools {

namespace {

constexpr std::int64_t kNsPerUs = 1000;

/// True when `frame` is a classical standard data frame of `Message`'s identifier and length
/// whose E2E CRC is right: only such frames may move the timeline.
template <typename Message>
bool is_valid(const hal::can::LoggedFrame& frame) {
  if (frame.type != hal::can::LoggedFrameType::data || frame.extended || frame.id != Message::kId ||
      frame.length != Message::kDlc) {
    return false;
  }
  const auto payload = frame.payload();
  return payload[hal::protocol::kE2eCrcByte] == hal::protocol::e2e_crc(Message::kE2eDataId, payload);
}

}  // namespace

LockstepTimeline::LockstepTimeline(std::int64_t subinterval_ns, std::int64_t idle_after_ns)
    : subinterval_ns_(subinterval_ns), idle_after_ns_(idle_after_ns) {}

LockstepTimeline::Role LockstepTimeline::role_of(const hal::can::LoggedFrame& frame, std::uint32_t& sync_tick) {
  namespace protocol = hal::protocol;
  if (is_valid<protocol::Sync>(frame)) {
    const auto sync = protocol::unpack<protocol::Sync>(frame.payload());
    if (!sync.ok()) return Role::other;
    sync_tick = sync.msg.tick;
    return Role::sync;
  }
  if (is_valid<protocol::EncoderBoomArm>(frame) || is_valid<protocol::EncoderBucket>(frame) ||
      is_valid<protocol::BucketForce>(frame)) {
    return Role::sensor;
  }
  return Role::other;
}

std::int64_t LockstepTimeline::current_subinterval() const {
  return sensor_subinterval_ >= 0 ? sensor_subinterval_ : sync_subinterval_;
}

void LockstepTimeline::hold(const hal::can::LoggedFrame& frame, std::int64_t subinterval, std::int64_t fixed_stamp_ns) {
  // Stable: after every frame of the same or an earlier subinterval (usually at the back).
  auto at = held_.end();
  while (at != held_.begin() && std::prev(at)->subinterval > subinterval) --at;
  held_.insert(at, Held{frame, subinterval, fixed_stamp_ns});
}

void LockstepTimeline::start_at(const hal::can::LoggedFrame& sync, std::uint32_t tick) {
  // Whatever is held belongs before the new start (a first start, or a new dig in the same
  // recording whose ticks begin again).
  release_before(kAfterStop);
  const std::int64_t tick_ns = static_cast<std::int64_t>(tick) * subinterval_ns_;
  std::int64_t t0 = (sync.timestamp_ns - tick_ns) / kNsPerUs * kNsPerUs;  // on whole µs, as the log
  if (last_stamp_ns_ != INT64_MIN && t0 + tick_ns <= last_stamp_ns_) t0 = last_stamp_ns_ + kNsPerUs - tick_ns;
  t0_ns_ = t0;
  started_ = true;
  idle_ = false;
  sensor_subinterval_ = -1;
}

void LockstepTimeline::add(const hal::can::LoggedFrame& frame) {
  std::uint32_t tick = 0;
  const Role role = role_of(frame, tick);
  if (role == Role::sync) {
    const bool restart =
        started_ && static_cast<std::int64_t>(tick) + hal::protocol::kE2eCounterModulo < current_subinterval();
    if (!started_ || restart || idle_) start_at(frame, tick);
    sync_subinterval_ = tick;
    last_sync_kernel_ns_ = frame.timestamp_ns;
    hold(frame, tick, -1);
  } else if (!started_) {
    hold(frame, kBeforeStart, frame.timestamp_ns);
    release_before(kBeforeStart + 1);  // nothing can come before it: out at once
  } else if (idle_ || frame.timestamp_ns - last_sync_kernel_ns_ > idle_after_ns_) {
    if (!idle_) {
      // SYNCs have stopped: time runs on as the kernel's, from the machine time reached.
      release_before(kAfterStop);
      idle_ = true;
      idle_offset_ns_ = t0_ns_ + current_subinterval() * subinterval_ns_ - last_sync_kernel_ns_;
    }
    hold(frame, kAfterStop, frame.timestamp_ns + idle_offset_ns_);
  } else if (role == Role::sensor) {
    const std::int64_t base = current_subinterval();
    const auto counter = hal::protocol::e2e_counter(frame.payload());
    const auto ahead =
        static_cast<std::int64_t>((counter - static_cast<std::uint8_t>(base)) & hal::protocol::kE2eCounterMask);
    sensor_subinterval_ = base + ahead;
    hold(frame, sensor_subinterval_, -1);
  } else {
    hold(frame, current_subinterval(), -1);
  }
  // Later frames sort at or after the current subinterval: everything before it is final.
  if (started_ && !idle_) release_before(current_subinterval());
}

void LockstepTimeline::release_before(std::int64_t limit) {
  while (!held_.empty() && (held_.front().subinterval < limit || limit == kAfterStop)) {
    Held& h = held_.front();
    std::int64_t stamp = 0;
    if (h.fixed_stamp_ns >= 0) {
      stamp = last_stamp_ns_ == INT64_MIN ? h.fixed_stamp_ns : std::max(h.fixed_stamp_ns, last_stamp_ns_);
    } else {
      const std::int64_t machine_ns = t0_ns_ + h.subinterval * subinterval_ns_;
      stamp = last_stamp_ns_ == INT64_MIN ? machine_ns : std::max(machine_ns, last_stamp_ns_ + kNsPerUs);
    }
    last_stamp_ns_ = stamp;
    h.frame.timestamp_ns = stamp;
    ready_.push_back(h.frame);
    held_.pop_front();
  }
}

std::size_t LockstepTimeline::take_ready(std::vector<hal::can::LoggedFrame>& out, bool all) {
  if (all) release_before(kAfterStop);
  const std::size_t n = ready_.size();
  out.insert(out.end(), ready_.begin(), ready_.end());
  ready_.clear();
  return n;
}

}  // namespace excavator::tools
