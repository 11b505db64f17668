#include "hal/link/bus_round_trip.hpp"

#include "hal/link/frame_packing.hpp"
#include "hal/protocol/excavator_messages.hpp"

namespace hal::link {

namespace {

template <typename Message>
bool through_codec(const Message& in, Message& out) {
  const protocol::PackedFrame packed = protocol::pack(in, 0);
  if (!packed.result.ok()) return false;
  const protocol::Unpacked<Message> unpacked = protocol::unpack<Message>(packed.payload());
  if (!unpacked.ok()) return false;
  out = unpacked.msg;
  return true;
}

}  // namespace

bool round_trip_sensors(const hal::io::SensorReading& sensors, hal::io::SensorReading& out) {
  SensorMessages m = to_messages(sensors);
  if (!through_codec(m.boom_arm, m.boom_arm) || !through_codec(m.bucket, m.bucket) ||
      !through_codec(m.force, m.force)) {
    return false;
  }
  out.theta_rad << m.boom_arm.theta2_rad, m.boom_arm.theta3_rad, m.bucket.theta4_rad;
  out.bucket_force.tangential_N = m.force.force_tangential_N;
  out.bucket_force.normal_N = m.force.force_normal_N;
  return true;
}

bool round_trip_command(const io::CylinderForces& command_N, io::CylinderForces& out_N) {
  protocol::CylinderCommand msg = to_message(command_N);
  if (!through_codec(msg, msg)) return false;
  out_N = from_message(msg);
  return true;
}

}  // namespace hal::link
