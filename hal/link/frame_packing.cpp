#include "hal/link/frame_packing.hpp"

namespace hal::link {

SensorMessages to_messages(const hal::io::SensorReading& sensors) {
  SensorMessages m;
  m.boom_arm.theta2_rad = sensors.theta_rad(0);
  m.boom_arm.theta3_rad = sensors.theta_rad(1);
  m.bucket.theta4_rad = sensors.theta_rad(2);
  m.force.force_tangential_N = sensors.bucket_force.tangential_N;
  m.force.force_normal_N = sensors.bucket_force.normal_N;
  return m;
}

protocol::CylinderCommand to_message(const io::CylinderForces& command_N) {
  protocol::CylinderCommand msg;
  msg.boom_force_setpoint_N = command_N(0);
  msg.arm_force_setpoint_N = command_N(1);
  msg.bucket_force_setpoint_N = command_N(2);
  return msg;
}

io::CylinderForces from_message(const protocol::CylinderCommand& msg) {
  return {msg.boom_force_setpoint_N, msg.arm_force_setpoint_N, msg.bucket_force_setpoint_N};
}

std::uint16_t saturate_u16(std::uint64_t value) {
  return static_cast<std::uint16_t>(value > 0xFFFFU ? 0xFFFFU : value);
}

std::uint8_t saturate_u8(std::uint64_t value) { return static_cast<std::uint8_t>(value > 0xFFU ? 0xFFU : value); }

}  // namespace hal::link
