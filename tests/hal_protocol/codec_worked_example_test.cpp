// Frames worked out by hand in docs/PROTOCOL.md ("Worked example"), byte for byte. These pin
// the wire format independently of both the generator and the test's DBC reader.
#include <array>
#include <cstdint>
#include <gtest/gtest.h>

#include "hal/protocol/excavator_messages.hpp"

namespace {

using hal::protocol::CylinderCommand;
using hal::protocol::EncoderBoomArm;
using hal::protocol::PackedFrame;

TEST(CodecWorkedExample, CylinderCommandFrameIsTheHandComputedOne) {
  // Raw values 100000/16 = 6250, -50000/16 = -3125, 1600/16 = 100; counter 5; data ID 0x1100.
  CylinderCommand command{};
  command.boom_force_setpoint_N = 100000.0;
  command.arm_force_setpoint_N = -50000.0;
  command.bucket_force_setpoint_N = 1600.0;
  const PackedFrame packed = pack(command, 5);
  ASSERT_TRUE(packed.result.ok());
  EXPECT_EQ(packed.id, 0x100U);
  EXPECT_EQ(packed.dlc, 8U);
  EXPECT_EQ(packed.data, (std::array<std::uint8_t, 8>{0x58, 0xA5, 0x86, 0x61, 0x79, 0x3E, 0x19, 0x00}));
}

TEST(CodecWorkedExample, EncoderBoomArmFrameIsTheHandComputedOne) {
  // Theta2 raw 0.25/1e-5 = 25000, Theta3 raw (-1.5 + 2.86)/1e-5 = 136000; counter 15.
  EncoderBoomArm encoders{};
  encoders.theta2_rad = 0.25;
  encoders.theta3_rad = -1.5;
  const PackedFrame packed = pack(encoders, 15);
  ASSERT_TRUE(packed.result.ok());
  EXPECT_EQ(packed.id, 0x181U);
  ASSERT_EQ(packed.dlc, 6U);
  EXPECT_EQ(packed.data, (std::array<std::uint8_t, 8>{0xAF, 0x8F, 0x1A, 0x06, 0xD0, 0x84, 0, 0}));
}

TEST(CodecWorkedExample, ForcesAreSentOnTheir16NewtonGrid) {
  // 100007 N is 6250.44 steps of 16 N: sent as 6250, received as 100000 N.
  CylinderCommand command{};
  command.boom_force_setpoint_N = 100007.0;
  const auto decoded = hal::protocol::unpack<CylinderCommand>(pack(command, 0).payload());
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded.msg.boom_force_setpoint_N, 100000.0);
}

}  // namespace
