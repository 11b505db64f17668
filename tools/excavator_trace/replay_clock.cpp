#include "tools/excavator_trace/replay_clock.hpp"

#include <algorithm>

#include "tools/excavator_trace/message_catalogue.hpp"

namespace excavator::trace {

namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;

/// The DBC cycle time of the message with identifier `id`, in ns; 0 for none.
std::int64_t cycle_ns(std::uint16_t id) {
  for (const MessageDescriptor& message : dbc_messages()) {
    if (message.id == id) return static_cast<std::int64_t>(message.cycle_time_ms) * kNsPerMs;
  }
  return 0;
}

}  // namespace

ReplayClock::ReplayClock(hal::can::ScriptedBus& bus, const ReplayScript* recorded, std::int64_t start_ns,
                         std::int64_t read_lead_ns)
    : bus_(bus),
      recorded_(recorded),
      read_lead_ns_(read_lead_ns),
      node_now_ns_(start_ns),
      tick_scheduled_ns_(start_ns) {
  bus_.set_time_ns(start_ns);
}

std::int64_t ReplayClock::now_ns() {
  if (recorded_ == nullptr) return bus_.now_ns();
  // A read after the tick's frames went out (the loop times its computation and restarts its
  // schedule from it): the recorded time of the last of them, as the recorded tick saw it.
  const auto sent = bus_.sent_frames();
  for (std::size_t i = accounted_; i < sent.size(); ++i) {
    const auto stream = recorded_->own_streams.find(sent[i].id);
    const std::size_t index = streams_.contains(sent[i].id) ? streams_.at(sent[i].id).sent : 0;
    std::size_t before = 0;  // frames of the same stream earlier in this tick
    for (std::size_t j = accounted_; j < i; ++j) before += sent[j].id == sent[i].id ? 1U : 0U;
    if (stream != recorded_->own_streams.end() && index + before < stream->second.size()) {
      node_now_ns_ = std::max(node_now_ns_, stream->second[index + before].frame.timestamp_ns);
    }
  }
  return node_now_ns_;
}

void ReplayClock::account_sent_frames() {
  const auto sent = bus_.sent_frames();
  for (; accounted_ < sent.size(); ++accounted_) {
    StreamTiming& s = streams_[sent[accounted_].id];
    ++s.sent;
    s.last_tick_ns = tick_scheduled_ns_;
    s.last_start_ns = node_now_ns_;
  }
}

std::optional<std::int64_t> ReplayClock::recorded_start(std::int64_t t_ns) const {
  std::optional<std::int64_t> start;
  for (const auto& [id, s] : streams_) {
    const std::int64_t cycle = cycle_ns(id);
    // One cycle after the previous frame, on the schedule it was sent on or on the one a late
    // tick started (the controller's schedule restarts from the tick that leaves
    // wait_for_plant).
    if (!s.last_tick_ns || cycle == 0 || (t_ns != *s.last_tick_ns + cycle && t_ns != s.last_start_ns + cycle)) continue;
    const auto stream = recorded_->own_streams.find(id);
    if (stream == recorded_->own_streams.end() || s.sent >= stream->second.size()) continue;
    const std::int64_t recorded_ns = stream->second[s.sent].frame.timestamp_ns - read_lead_ns_;
    start = start ? std::min(*start, recorded_ns) : recorded_ns;
  }
  return start;
}

void ReplayClock::sleep_until(std::int64_t t_ns) {
  if (recorded_ == nullptr) {
    bus_.set_time_ns(t_ns);
    return;
  }
  static_cast<void>(now_ns());  // the frames of the tick before, as it ended
  account_sent_frames();
  // A tick the recorded frames place starts then, even before its schedule here: the recorded
  // loop's schedule is what the replay follows (the two differ by what the replay cannot see,
  // e.g. the computation time of the tick the loop restarted its schedule from).
  const auto start = recorded_start(t_ns);
  node_now_ns_ = std::max(node_now_ns_, start ? *start : t_ns);
  tick_scheduled_ns_ = t_ns;
  bus_.set_time_ns(node_now_ns_);
}

void ReplayTicker::start(std::int64_t period_ns) {
  period_ns_ = period_ns > 0 ? period_ns : 1;
  origin_ns_ = clock_.now_ns() + period_ns_;
  next_ns_ = origin_ns_;
}

std::uint64_t ReplayTicker::wait_next() {
  clock_.sleep_until(next_ns_);
  const std::int64_t late_ns = clock_.now_ns() - next_ns_;
  const std::int64_t periods = 1 + (late_ns > 0 ? late_ns / period_ns_ : 0);
  next_ns_ += periods * period_ns_;
  return static_cast<std::uint64_t>(periods);
}

}  // namespace excavator::trace
