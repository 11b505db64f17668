#include "hal/link/controller_link.hpp"

#include "hal/link/frame_packing.hpp"
#include "hal/link/protocol_ids.hpp"

namespace hal::link {

namespace {

using hal::io::FaultCode;
using hal::io::PlantState;

}  // namespace

ControllerLink::ControllerLink(can::CanBus& bus, hal::io::LoopClock& clock) : bus_(bus), clock_(clock) {}

void ControllerLink::accept(const can::CanFrame& frame) {
  ++frames_seen_;
  const std::span<const std::uint8_t> bytes = frame.payload();
  FaultCode verdict = FaultCode::none;
  switch (frame.id) {
    case protocol::EncoderBoomArm::kId: {
      const auto r = boom_arm_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        stage(boom_arm_rx_.e2e().last_counter());
        staged_.reading.theta_rad(0) = r.msg.theta2_rad;
        staged_.reading.theta_rad(1) = r.msg.theta3_rad;
        staged_.boom_arm = true;
        commit();
      }
      break;
    }
    case protocol::EncoderBucket::kId: {
      const auto r = bucket_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        stage(bucket_rx_.e2e().last_counter());
        staged_.reading.theta_rad(2) = r.msg.theta4_rad;
        staged_.bucket = true;
        commit();
      }
      break;
    }
    case protocol::BucketForce::kId: {
      const auto r = force_rx_.receive(bytes, frames_seen_);
      verdict = classify(r, rejections_);
      if (verdict == FaultCode::none) {
        stage(force_rx_.e2e().last_counter());
        staged_.reading.bucket_force.tangential_N = r.msg.force_tangential_N;
        staged_.reading.bucket_force.normal_N = r.msg.force_normal_N;
        staged_.force = true;
        commit();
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

void ControllerLink::stage(std::uint8_t counter) {
  if (staged_.counter != counter) {
    // A frame of another subinterval: whatever was staged will not complete any more.
    staged_.counter = counter;
    staged_.boom_arm = staged_.bucket = staged_.force = false;
  }
}

void ControllerLink::commit() {
  if (!(staged_.boom_arm && staged_.bucket && staged_.force)) return;
  const auto counter = static_cast<std::uint8_t>(staged_.counter);
  if (last_committed_counter_ < 0) {
    committed_subinterval_ = counter;  // the plant's first subinterval we see (0 in lockstep)
  } else {
    const auto step = static_cast<std::uint8_t>((counter - last_committed_counter_) & protocol::kE2eCounterMask);
    committed_subinterval_ += step;
  }
  last_committed_counter_ = counter;
  pending_.reading = staged_.reading;
  pending_.reading.source_tick = committed_subinterval_;
  complete_since_read_ = true;
  staged_.boom_arm = staged_.bucket = staged_.force = false;
}

bool ControllerLink::next_frame(can::CanFrame& frame) { return bus_.receive(frame) == can::ReceiveStatus::frame; }

void ControllerLink::drain() {
  can::CanFrame frame;
  while (next_frame(frame)) {
    if (in_blocks(kControllerListensTo, frame.id)) {
      accept(frame);
    } else {
      count(rejections_.foreign_id);
    }
  }
  pending_.bus_off = bus_.health().bus_off;
}

hal::io::SensorSetStatus ControllerLink::read_next_sensor_set(hal::io::SensorSnapshot& out, std::int64_t deadline_ns,
                                                              std::int64_t now_ns, std::uint64_t subinterval) {
  using hal::io::SensorSetStatus;
  flush();  // the SYNCs this wait is for may still be queued
  const auto wanted = static_cast<std::uint8_t>(subinterval & protocol::kE2eCounterMask);
  SensorSetStatus status = SensorSetStatus::timeout;
  can::CanFrame frame;
  // The caller's budget, measured from its own clock reading; see the waits below.
  const std::int64_t budget_ns = deadline_ns - now_ns;
  std::int64_t remaining = budget_ns;
  for (;;) {
    if (next_frame(frame)) {
      if (!in_blocks(kControllerListensTo, frame.id)) {
        count(rejections_.foreign_id);
        continue;
      }
      accept(frame);
      if (complete_since_read_ && last_committed_counter_ == wanted) {
        status = SensorSetStatus::complete;
        break;
      }
      // An accepted frame of a later subinterval (up to half the counter circle ahead): the
      // wanted set will not complete, one of its frames was rejected. The new frame stays
      // staged for the next call. Rejected frames (stale replays) prove nothing and are passed.
      const auto ahead = static_cast<std::uint8_t>((staged_.counter - wanted) & protocol::kE2eCounterMask);
      if (staged_.counter >= 0 && ahead >= 1 && ahead <= 7) {
        status = SensorSetStatus::skipped;
        break;
      }
      continue;
    }
    if (remaining <= 0) break;
    const can::WaitStatus w = bus_.wait_readable(remaining);
    if (w == can::WaitStatus::readable) {
      // Frames came (the set may be arriving in pieces): the plant is there, and the next wait
      // gets the whole budget again, without a clock read. The budget bounds the plant's
      // silence, not the sum of the waits.
      remaining = budget_ns;
      continue;
    }
    // A wait that ended without frames (its timeout, a signal) or a backend that cannot wait
    // (polled): the clock says what is left; one last look, then the deadline ends it.
    if (w != can::WaitStatus::timeout) clock_.yield();
    remaining = deadline_ns - clock_.now_ns();
  }
  pending_.bus_off = bus_.health().bus_off;
  // Only the wanted subinterval's set makes this tick's sensors complete.
  if (status != SensorSetStatus::complete) complete_since_read_ = false;
  hand_over(out);
  return status;
}

void ControllerLink::read_sensors(hal::io::SensorSnapshot& out) {
  flush();
  drain();
  hand_over(out);
}

void ControllerLink::hand_over(hal::io::SensorSnapshot& out) {
  pending_.complete = complete_since_read_;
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
  complete_since_read_ = false;
  pending_.value_out_of_range = false;
  pending_.last_rejection = FaultCode::none;
}

void ControllerLink::send_command(const io::CylinderForces& command_N) {
  outgoing_.push(bus_, to_message(command_N), command_counter_, sends_);
}

void ControllerLink::send_syncs(std::uint32_t first_tick, std::uint32_t last_tick) {
  for (std::uint32_t tick = first_tick; tick <= last_tick; ++tick) {
    protocol::Sync msg;
    msg.tick = tick;
    outgoing_.push(bus_, msg, sync_counter_, sends_);
    if (tick == last_tick) break;  // last_tick may be the largest tick: no wrap-around
  }
}

void ControllerLink::flush() { outgoing_.flush(bus_, sends_); }

void ControllerLink::send_status(const hal::io::ControllerStatusReport& status) {
  protocol::ControllerStatus msg;
  msg.controller_state = static_cast<protocol::ControllerState>(status.state);
  msg.fault_code = static_cast<protocol::FaultCode>(status.fault);
  msg.rejected_frames = saturate_u16(status.rejected_frames);
  msg.lost_frames = saturate_u16(status.lost_frames);
  msg.cycle_overruns = saturate_u8(status.cycle_overruns);
  outgoing_.push(bus_, msg, status_counter_, sends_);
}

}  // namespace hal::link
