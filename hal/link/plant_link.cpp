#include "hal/link/plant_link.hpp"

#include "hal/link/frame_packing.hpp"
#include "hal/link/protocol_ids.hpp"

namespace hal::link {

namespace {

using hal::io::ControllerState;
using hal::io::FaultCode;

}  // namespace

PlantLink::PlantLink(can::CanBus& bus, hal::io::LoopClock& clock) : bus_(bus), clock_(clock) {}

void PlantLink::accept(const can::CanFrame& frame, hal::io::PlantInputs& out) {
  ++frames_seen_;
  const std::span<const std::uint8_t> bytes = frame.payload();
  FaultCode verdict = FaultCode::none;
  switch (frame.id) {
    case protocol::CylinderCommand::kId: {
      const auto r = command_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        out.command_received = true;
        out.command_N = from_message(r.msg);
      }
      break;
    }
    case protocol::Sync::kId: {
      const auto r = sync_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        ++out.syncs_received;
        out.last_sync_tick = r.msg.tick;
      }
      break;
    }
    case protocol::ControllerStatus::kId: {
      const auto r = status_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        sticky_.controller_status_seen = true;
        sticky_.controller_state = static_cast<ControllerState>(r.msg.controller_state);
        sticky_.controller_fault = r.msg.fault_code;
      }
      break;
    }
    default: count(rejections_.foreign_id); break;
  }
  if (verdict != FaultCode::none) out.last_rejection = verdict;
}

void PlantLink::drain(hal::io::PlantInputs& out) {
  out = hal::io::PlantInputs{};
  can::CanFrame frame;
  while (bus_.receive(frame) == can::ReceiveStatus::frame) {
    if (in_blocks(kPlantListensTo, frame.id)) {
      accept(frame, out);
    } else {
      count(rejections_.foreign_id);
    }
  }
  out.controller_status_seen = sticky_.controller_status_seen;
  out.controller_state = sticky_.controller_state;
  out.controller_fault = sticky_.controller_fault;
  out.bus_off = bus_.health().bus_off;
  rejections_.lost = 0;
  add(rejections_.lost, command_rx_.e2e_counters().lost_frames);
  add(rejections_.lost, sync_rx_.e2e_counters().lost_frames);
  add(rejections_.lost, status_rx_.e2e_counters().lost_frames);
  out.rejected_frames = rejections_.total();
  out.lost_frames = rejections_.lost;
}

bool PlantLink::wait_for_input(std::int64_t deadline_ns, std::int64_t now_ns) {
  for (bool first = true;; first = false) {
    const std::int64_t remaining = deadline_ns - (first ? now_ns : clock_.now_ns());
    if (remaining <= 0) return false;
    const can::WaitStatus w = bus_.wait_readable(remaining);
    if (w == can::WaitStatus::readable) return true;
    if (w == can::WaitStatus::timeout) return false;
    clock_.yield();  // a backend that cannot wait is polled
  }
}

void PlantLink::send_sensors(const hal::io::SensorReading& sensors, std::uint64_t subinterval) {
  const SensorMessages m = to_messages(sensors);
  // One counter for the three frames of a subinterval: each message's counter still steps
  // by one per frame, and the receiver assembles a set from frames with equal counters.
  // Boom/arm last. A set is never split by an early flush: the receiver may act on it whole.
  if (outgoing_.size() + 3 > FrameSendQueue::kCapacity) flush();
  const auto counter = static_cast<std::uint8_t>(subinterval % protocol::kE2eCounterModulo);
  std::uint8_t c = counter;
  outgoing_.push(bus_, m.bucket, c, sends_);
  c = counter;
  outgoing_.push(bus_, m.force, c, sends_);
  c = counter;
  outgoing_.push(bus_, m.boom_arm, c, sends_);
}

void PlantLink::flush() { outgoing_.flush(bus_, sends_); }

void PlantLink::send_status(const hal::io::PlantStatusReport& status) {
  protocol::PlantStatus msg;
  msg.plant_state = static_cast<protocol::PlantState>(status.state);
  msg.fault_code = static_cast<protocol::FaultCode>(status.fault);
  msg.rejected_frames = saturate_u16(status.rejected_frames);
  msg.lost_frames = saturate_u16(status.lost_frames);
  msg.cycle_overruns = saturate_u8(status.cycle_overruns);
  outgoing_.push(bus_, msg, status_counter_, sends_);
}

}  // namespace hal::link
