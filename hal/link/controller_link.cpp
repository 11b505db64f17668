#include "hal/link/controller_link.hpp"

#include "hal/link/protocol_ids.hpp"

namespace hal::link {

namespace {

using excavator::app::FaultCode;
using excavator::app::PlantState;

bool in_blocks(std::uint16_t id) {
  for (const IdBlock& b : kControllerListensTo) {
    if (id >= b.first && id <= b.last) return true;
  }
  return false;
}

}  // namespace

ControllerLink::ControllerLink(can::CanBus& bus, excavator::app::LoopClock& clock) : bus_(bus), clock_(clock) {}

void ControllerLink::accept(const can::CanFrame& frame) {
  ++frames_seen_;
  const std::span<const std::uint8_t> bytes = frame.payload();
  FaultCode verdict = FaultCode::none;
  switch (frame.id) {
    case protocol::EncoderBoomArm::kId: {
      const std::uint32_t lost_before = boom_arm_rx_.e2e_counters().lost_frames;
      const auto r = boom_arm_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        const std::uint32_t gap = boom_arm_rx_.e2e_counters().lost_frames - lost_before;
        encoder_frames_ += 1 + static_cast<std::int64_t>(gap);
        pending_.reading.theta_rad(0) = r.msg.theta2_rad;
        pending_.reading.theta_rad(1) = r.msg.theta3_rad;
        pending_.reading.source_tick = encoder_frames_;
        have_boom_arm_ = true;
      }
      break;
    }
    case protocol::EncoderBucket::kId: {
      const auto r = bucket_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        pending_.reading.theta_rad(2) = r.msg.theta4_rad;
        have_bucket_ = true;
      }
      break;
    }
    case protocol::BucketForce::kId: {
      const auto r = force_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        pending_.reading.bucket_force.tangential_N = r.msg.force_tangential_N;
        pending_.reading.bucket_force.normal_N = r.msg.force_normal_N;
        have_force_ = true;
      }
      break;
    }
    case protocol::PlantStatus::kId: {
      const auto r = plant_status_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        pending_.plant_status_seen = true;
        pending_.plant_state = static_cast<PlantState>(r.msg.plant_state);
      }
      break;
    }
    default:
      // Inside our blocks but not a message we expect (another node, a misconfigured
      // sender, or our own status ID from a second controller): rejected and counted.
      count(rejections_.foreign_id);
      break;
  }
  if (verdict == FaultCode::value_out_of_range) pending_.value_out_of_range = true;
  if (verdict != FaultCode::none) pending_.last_rejection = verdict;
}

void ControllerLink::drain(bool stop_when_complete) {
  can::CanFrame frame;
  while (!(stop_when_complete && complete()) && bus_.receive(frame) == can::ReceiveStatus::frame) {
    if (in_blocks(frame.id)) {
      accept(frame);
    } else {
      count(rejections_.foreign_id);
    }
  }
  pending_.bus_off = bus_.health().bus_off;
}

bool ControllerLink::read_next_sensor_set(excavator::app::SensorSnapshot& out, std::int64_t deadline_ns) {
  for (;;) {
    drain(true);
    if (complete()) break;
    const std::int64_t remaining = deadline_ns - clock_.now_ns();
    if (remaining <= 0) break;
    const can::WaitStatus w = bus_.wait_readable(remaining);
    if (w == can::WaitStatus::timeout) {
      drain(true);
      break;
    }
    if (w != can::WaitStatus::readable) {
      // A backend that cannot wait is polled until the deadline.
      clock_.yield();
    }
  }
  const bool got = complete();
  hand_over(out);
  return got;
}

void ControllerLink::read_sensors(excavator::app::SensorSnapshot& out) {
  drain(false);
  hand_over(out);
}

void ControllerLink::hand_over(excavator::app::SensorSnapshot& out) {
  pending_.complete = complete();
  if (pending_.complete) pending_.ever_complete = true;
  pending_.rejected_frames = rejections_.total();
  rejections_.lost = 0;
  add(rejections_.lost, boom_arm_rx_.e2e_counters().lost_frames);
  add(rejections_.lost, bucket_rx_.e2e_counters().lost_frames);
  add(rejections_.lost, force_rx_.e2e_counters().lost_frames);
  add(rejections_.lost, plant_status_rx_.e2e_counters().lost_frames);
  pending_.lost_frames = rejections_.lost;
  out = pending_;
  // What is reported once is not reported again: completeness and rejections are per read.
  have_boom_arm_ = have_bucket_ = have_force_ = false;
  pending_.value_out_of_range = false;
  pending_.last_rejection = FaultCode::none;
}

template <typename Message>
void ControllerLink::transmit(const Message& msg, std::uint8_t& counter) {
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

void ControllerLink::send_command(const excavator::model::CylinderForces& command_N) {
  protocol::CylinderCommand msg;
  msg.boom_force_setpoint_N = command_N(0);
  msg.arm_force_setpoint_N = command_N(1);
  msg.bucket_force_setpoint_N = command_N(2);
  transmit(msg, command_counter_);
}

void ControllerLink::send_sync(std::uint32_t tick) {
  protocol::Sync msg;
  msg.tick = tick;
  transmit(msg, sync_counter_);
}

void ControllerLink::send_status(const excavator::app::ControllerStatusReport& status) {
  protocol::ControllerStatus msg;
  msg.controller_state = static_cast<protocol::ControllerState>(status.state);
  msg.fault_code = static_cast<protocol::FaultCode>(status.fault);
  msg.rejected_frames = static_cast<std::uint16_t>(status.rejected_frames > 0xFFFFU ? 0xFFFFU : status.rejected_frames);
  msg.lost_frames = static_cast<std::uint16_t>(status.lost_frames > 0xFFFFU ? 0xFFFFU : status.lost_frames);
  msg.cycle_overruns = static_cast<std::uint8_t>(status.cycle_overruns > 0xFFU ? 0xFFU : status.cycle_overruns);
  transmit(msg, status_counter_);
}

}  // namespace hal::link
