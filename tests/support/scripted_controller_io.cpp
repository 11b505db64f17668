#include "tests/support/scripted_controller_io.hpp"

#include <algorithm>

namespace excavator::test_support {

using hal::io::FaultCode;
using hal::io::SensorSetStatus;
using hal::io::SensorSnapshot;

SensorTraffic SensorTraffic::silence() {
  SensorTraffic t;
  t.complete_set = false;
  t.plant_status.reset();
  return t;
}

SensorTraffic SensorTraffic::rejected_frame(FaultCode reason) {
  SensorTraffic t;
  t.complete_set = false;
  t.rejected = 1;
  t.rejection = reason;
  return t;
}

SetAnswer SetAnswer::skipped() { return {SensorSetStatus::skipped, SensorTraffic::rejected_frame(FaultCode::bad_crc)}; }

SetAnswer SetAnswer::times_out() { return {SensorSetStatus::timeout, SensorTraffic::silence()}; }

ScriptedControllerIo::ScriptedControllerIo(FakeLoopClock& clock, PortTrace& trace,
                                           const hal::io::SensorReading& reading)
    : clock_(clock), trace_(trace), reading_(reading) {}

void ScriptedControllerIo::script_reads(std::uint64_t first, std::uint64_t last, const SensorTraffic& traffic) {
  for (std::uint64_t i = first; i <= last; ++i) by_read_[i] = traffic;
}

bool ScriptedControllerIo::synced(std::uint64_t tick) const {
  for (const SyncRecord& s : syncs_) {
    if (s.first_tick <= tick && tick <= s.last_tick) return true;
  }
  return false;
}

void ScriptedControllerIo::apply(const SensorTraffic& traffic, std::int64_t source_tick, SensorSnapshot& out) {
  state_.complete = traffic.complete_set;
  if (traffic.complete_set) {
    state_.reading = traffic.values.value_or(reading_);
    state_.reading.source_tick = source_tick;
    state_.ever_complete = true;
  }
  state_.value_out_of_range = traffic.value_out_of_range;
  state_.last_rejection = FaultCode::none;
  if (traffic.rejected > 0) {
    state_.rejected_frames += traffic.rejected;
    state_.last_rejection = traffic.rejection;
  }
  if (traffic.value_out_of_range) {
    ++state_.rejected_frames;  // the link rejects such a frame, and counts it
    state_.last_rejection = FaultCode::value_out_of_range;
  }
  state_.lost_frames += traffic.lost;
  if (traffic.plant_status) {
    state_.plant_status_seen = true;
    state_.plant_state = answer_handover_ && handover_asked_ ? hal::io::PlantState::locked : *traffic.plant_status;
  }
  state_.bus_off = traffic.bus_off;
  out = state_;
}

void ScriptedControllerIo::read_sensors(SensorSnapshot& out) {
  trace_.add(PortCall::read_sensors, clock_.peek_ns());
  read_times_.push_back(clock_.peek_ns());
  const auto scripted = by_read_.find(realtime_reads_);
  const SensorTraffic& traffic = scripted != by_read_.end() ? scripted->second : default_traffic_;
  apply(traffic, static_cast<std::int64_t>(realtime_reads_), out);
  ++realtime_reads_;
  ++reads_;
  clock_.advance_ns(read_cost_ns_);
}

SensorSetStatus ScriptedControllerIo::read_next_sensor_set(SensorSnapshot& out, std::int64_t deadline_ns,
                                                           std::int64_t now_ns, std::uint64_t subinterval) {
  const std::int64_t start_ns = clock_.peek_ns();
  const std::int64_t budget_ns = std::max<std::int64_t>(deadline_ns - now_ns, 0);
  trace_.add(PortCall::read_sensor_set, start_ns, subinterval);
  SetAnswer answer{SensorSetStatus::complete, default_traffic_};
  if (const auto by_call = by_call_.find(set_calls_); by_call != by_call_.end()) {
    answer = by_call->second;
  } else if (const auto by_set = by_subinterval_.find(subinterval); by_set != by_subinterval_.end()) {
    answer = by_set->second;
  }
  if (answer.outcome == SensorSetStatus::complete) {
    if (!synced(subinterval)) {
      ++unrequested_set_waits_;  // a plant answers only what it was asked for
      answer = SetAnswer::times_out();
    } else if (round_trip_ns_ > budget_ns) {
      answer = SetAnswer::times_out();  // the answer comes after the wait's budget
    }
  }
  SensorTraffic traffic = answer.traffic;
  if (answer.outcome == SensorSetStatus::complete) {
    clock_.advance_ns(round_trip_ns_);
    traffic.complete_set = true;
  } else {
    traffic.complete_set = false;
    if (answer.outcome == SensorSetStatus::timeout) clock_.advance_ns(budget_ns);
  }
  apply(traffic, static_cast<std::int64_t>(subinterval), out);
  set_requests_.push_back({subinterval, deadline_ns, now_ns, start_ns, answer.outcome});
  ++set_calls_;
  ++reads_;
  return answer.outcome;
}

void ScriptedControllerIo::send_command(const hal::io::CylinderForces& command_N) {
  trace_.add(PortCall::send_command, clock_.peek_ns());
  commands_.push_back({command_N, clock_.peek_ns(), reads_});
}

void ScriptedControllerIo::send_syncs(std::uint32_t first_tick, std::uint32_t last_tick) {
  trace_.add(PortCall::send_syncs, clock_.peek_ns(), first_tick, last_tick);
  syncs_.push_back({first_tick, last_tick, clock_.peek_ns(), reads_});
}

void ScriptedControllerIo::send_status(const hal::io::ControllerStatusReport& status) {
  trace_.add(PortCall::send_status, clock_.peek_ns());
  statuses_.push_back({status, clock_.peek_ns(), reads_});
  if (status.state == hal::io::ControllerState::finished) handover_asked_ = true;
}

}  // namespace excavator::test_support
