#include "hal/link/bus_round_trip.hpp"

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

bool round_trip_sensors(const excavator::plant::PlantSensors& sensors, excavator::control::SensorReading& out) {
  protocol::EncoderBoomArm boom_arm;
  boom_arm.theta2_rad = sensors.theta_rad(0);
  boom_arm.theta3_rad = sensors.theta_rad(1);
  protocol::EncoderBucket bucket;
  bucket.theta4_rad = sensors.theta_rad(2);
  protocol::BucketForce force;
  force.force_tangential_N = sensors.bucket_force.tangential_N;
  force.force_normal_N = sensors.bucket_force.normal_N;
  if (!through_codec(boom_arm, boom_arm) || !through_codec(bucket, bucket) || !through_codec(force, force)) {
    return false;
  }
  out.theta_rad << boom_arm.theta2_rad, boom_arm.theta3_rad, bucket.theta4_rad;
  out.bucket_force.tangential_N = force.force_tangential_N;
  out.bucket_force.normal_N = force.force_normal_N;
  return true;
}

bool round_trip_command(const excavator::model::CylinderForces& command_N, excavator::model::CylinderForces& out_N) {
  protocol::CylinderCommand msg;
  msg.boom_force_setpoint_N = command_N(0);
  msg.arm_force_setpoint_N = command_N(1);
  msg.bucket_force_setpoint_N = command_N(2);
  if (!through_codec(msg, msg)) return false;
  out_N << msg.boom_force_setpoint_N, msg.arm_force_setpoint_N, msg.bucket_force_setpoint_N;
  return true;
}

}  // namespace hal::link
