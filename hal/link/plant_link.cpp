#include "hal/link/plant_link.hpp"

#include "hal/link/protocol_ids.hpp"

namespace hal::link {

namespace {

using excavator::app::ControllerState;
using excavator::app::FaultCode;

bool in_blocks(std::uint16_t id) {
  for (const IdBlock& b : kPlantListensTo) {
    if (id >= b.first && id <= b.last) return true;
  }
  return false;
}

}  // namespace

PlantLink::PlantLink(can::CanBus& bus, excavator::app::LoopClock& clock) : bus_(bus), clock_(clock) {}

void PlantLink::accept(const can::CanFrame& frame, excavator::plant::PlantInputs& out) {
  ++frames_seen_;
  const std::span<const std::uint8_t> bytes = frame.payload();
  FaultCode verdict = FaultCode::none;
  switch (frame.id) {
    case protocol::CylinderCommand::kId: {
      const auto r = command_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        out.command_received = true;
        out.command_N << r.msg.boom_force_setpoint_N, r.msg.arm_force_setpoint_N, r.msg.bucket_force_setpoint_N;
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
      }
      break;
    }
    default:
      count(rejections_.foreign_id);
      break;
  }
  if (verdict != FaultCode::none) out.last_rejection = verdict;
}

void PlantLink::drain(excavator::plant::PlantInputs& out) {
  out = excavator::plant::PlantInputs{};
  can::CanFrame frame;
  while (bus_.receive(frame) == can::ReceiveStatus::frame) {
    if (in_blocks(frame.id)) {
      accept(frame, out);
    } else {
      count(rejections_.foreign_id);
    }
  }
  out.controller_status_seen = sticky_.controller_status_seen;
  out.controller_state = sticky_.controller_state;
  out.bus_off = bus_.health().bus_off;
  rejections_.lost = 0;
  add(rejections_.lost, command_rx_.e2e_counters().lost_frames);
  add(rejections_.lost, sync_rx_.e2e_counters().lost_frames);
  add(rejections_.lost, status_rx_.e2e_counters().lost_frames);
  out.rejected_frames = rejections_.total();
  out.lost_frames = rejections_.lost;
}

bool PlantLink::wait_for_input(std::int64_t deadline_ns) {
  for (;;) {
    const std::int64_t remaining = deadline_ns - clock_.now_ns();
    if (remaining <= 0) return false;
    const can::WaitStatus w = bus_.wait_readable(remaining);
    if (w == can::WaitStatus::readable) return true;
    if (w == can::WaitStatus::timeout) return false;
    clock_.yield();  // a backend that cannot wait is polled
  }
}

template <typename Message>
void PlantLink::transmit(const Message& msg, std::uint8_t& counter) {
  const protocol::PackedFrame packed = protocol::pack(msg, counter);
  if (!packed.result.ok()) {
    ++sends_.unencodable;
    return;
  }
  counter = protocol::e2e_next_counter(counter);
  const can::CanFrame frame = can::make_frame(static_cast<std::uint16_t>(packed.id), packed.payload());
  if (bus_.send(frame) == can::SendStatus::ok) {
    ++sends_.sent;
  } else {
    ++sends_.bus_refused;
  }
}

void PlantLink::send_sensors(const excavator::plant::PlantSensors& sensors, std::uint64_t subinterval) {
  protocol::EncoderBoomArm boom_arm;
  boom_arm.theta2_rad = sensors.theta_rad(0);
  boom_arm.theta3_rad = sensors.theta_rad(1);
  protocol::EncoderBucket bucket;
  bucket.theta4_rad = sensors.theta_rad(2);
  protocol::BucketForce force;
  force.force_tangential_N = sensors.bucket_force.tangential_N;
  force.force_normal_N = sensors.bucket_force.normal_N;
  // Queued: one bus call per flush (one system call on SocketCAN). Boom/arm last: the
  // controller's subinterval count follows the boom/arm frame, and a set is complete with it.
  if (queued_ + 3 > kQueueFrames) flush();
  // One counter for the three frames of a subinterval: each message's counter still steps
  // by one per frame, and the receiver assembles a set from frames with equal counters.
  const auto counter = static_cast<std::uint8_t>(subinterval % protocol::kE2eCounterModulo);
  std::uint8_t c = counter;
  if (pack_into(bucket, c, queue_[queued_])) ++queued_;
  c = counter;
  if (pack_into(force, c, queue_[queued_])) ++queued_;
  c = counter;
  if (pack_into(boom_arm, c, queue_[queued_])) ++queued_;
}

void PlantLink::flush() {
  if (queued_ == 0) return;
  const std::size_t sent = bus_.send_many(std::span<const can::CanFrame>(queue_.data(), queued_));
  sends_.sent += sent;
  sends_.bus_refused += queued_ - sent;
  queued_ = 0;
}

template <typename Message>
bool PlantLink::pack_into(const Message& msg, std::uint8_t& counter, can::CanFrame& frame) {
  const protocol::PackedFrame packed = protocol::pack(msg, counter);
  if (!packed.result.ok()) {
    ++sends_.unencodable;
    return false;
  }
  counter = protocol::e2e_next_counter(counter);
  frame = can::make_frame(static_cast<std::uint16_t>(packed.id), packed.payload());
  return true;
}

void PlantLink::send_status(const excavator::plant::PlantStatusReport& status) {
  flush();  // keeps the order: sensors queued before this status go out before it
  protocol::PlantStatus msg;
  msg.plant_state = static_cast<protocol::PlantState>(status.state);
  msg.fault_code = static_cast<protocol::FaultCode>(status.fault);
  msg.rejected_frames = static_cast<std::uint16_t>(status.rejected_frames > 0xFFFFU ? 0xFFFFU : status.rejected_frames);
  msg.lost_frames = static_cast<std::uint16_t>(status.lost_frames > 0xFFFFU ? 0xFFFFU : status.lost_frames);
  msg.cycle_overruns = static_cast<std::uint8_t>(status.cycle_overruns > 0xFFU ? 0xFFU : status.cycle_overruns);
  transmit(msg, status_counter_);
}

}  // namespace hal::link
