#include "tests/support/scripted_plant_io.hpp"

namespace excavator::test_support {

PlantTraffic PlantTraffic::command(const hal::io::CylinderForces& command_N) {
  PlantTraffic t;
  t.command_N = command_N;
  return t;
}

PlantTraffic PlantTraffic::sync_burst(int count, std::uint32_t last_tick) {
  PlantTraffic t;
  t.syncs = count;
  t.last_sync_tick = last_tick;
  return t;
}

void ScriptedPlantIo::drain(hal::io::PlantInputs& out) {
  trace_.add(PortCall::plant_drain, clock_.peek_ns());
  out = hal::io::PlantInputs{};
  if (const auto scripted = by_drain_.find(drains_); scripted != by_drain_.end()) {
    const PlantTraffic& t = scripted->second;
    if (t.command_N) {
      out.command_received = true;
      out.command_N = *t.command_N;
    }
    out.syncs_received = t.syncs;
    out.last_sync_tick = t.last_sync_tick;
    if (t.controller_status) {
      sticky_.controller_status_seen = true;
      sticky_.controller_state = *t.controller_status;
      sticky_.controller_fault = t.controller_fault;
    }
    sticky_.rejected_frames += t.rejected;
    sticky_.lost_frames += t.lost;
    if (t.rejected > 0) out.last_rejection = t.rejection;
    out.bus_off = t.bus_off;
  }
  out.controller_status_seen = sticky_.controller_status_seen;
  out.controller_state = sticky_.controller_state;
  out.controller_fault = sticky_.controller_fault;
  out.rejected_frames = sticky_.rejected_frames;
  out.lost_frames = sticky_.lost_frames;
  ++drains_;
  if (stop_ != nullptr && drains_ >= stop_after_drains_) *stop_ = 1;
}

bool ScriptedPlantIo::wait_for_input(std::int64_t caller_deadline_ns, std::int64_t now_ns) {
  // As the link does: the wait is measured from the caller's reading of the clock.
  const std::int64_t deadline_ns = clock_.peek_ns() + (caller_deadline_ns - now_ns);
  trace_.add(PortCall::plant_wait_for_input, clock_.peek_ns(), static_cast<std::uint64_t>(deadline_ns));
  ++waits_;
  const auto scripted = by_drain_.find(drains_);
  if (scripted != by_drain_.end() && !scripted->second.empty() && clock_.peek_ns() + input_latency_ns_ <= deadline_ns) {
    clock_.advance_ns(input_latency_ns_);
    return true;
  }
  clock_.advance_to_ns(deadline_ns);
  return false;
}

void ScriptedPlantIo::send_sensors(const hal::io::SensorReading& sensors, std::uint64_t subinterval) {
  trace_.add(PortCall::plant_send_sensors, clock_.peek_ns(), subinterval);
  sensors_.push_back({subinterval, sensors, clock_.peek_ns(), drains_});
  ++queued_;
}

void ScriptedPlantIo::flush() {
  trace_.add(PortCall::plant_flush, clock_.peek_ns(), queued_);
  flushed_sets_.push_back(queued_);
  queued_ = 0;
}

void ScriptedPlantIo::send_status(const hal::io::PlantStatusReport& status) {
  trace_.add(PortCall::plant_send_status, clock_.peek_ns());
  statuses_.push_back({status, clock_.peek_ns(), drains_});
}

}  // namespace excavator::test_support
