// CanFrame: validity, payload view, message comparison, construction from bytes.
#include <array>
#include <cstdint>
#include <gtest/gtest.h>

#include "hal/can/can_frame.hpp"

namespace hal::can {
namespace {

TEST(CanFrame, IsValidOnlyWithAnElevenBitIdAndAtMostEightBytes) {
  CanFrame frame;
  frame.id = 0x7FF;
  frame.dlc = 8;
  EXPECT_TRUE(frame.is_valid());
  frame.id = 0x800;
  EXPECT_FALSE(frame.is_valid()) << "0x800 needs 12 bits";
  frame.id = 0x123;
  frame.dlc = 9;
  EXPECT_FALSE(frame.is_valid()) << "classical CAN carries at most 8 bytes";
}

TEST(CanFrame, MakeFrameCopiesThePayloadAndSetsTheLength) {
  const std::array<std::uint8_t, 3> bytes{0xDE, 0xAD, 0xBE};
  const CanFrame frame = make_frame(0x321, bytes);
  EXPECT_EQ(frame.id, 0x321);
  EXPECT_EQ(frame.dlc, 3);
  EXPECT_EQ(frame.data, (std::array<std::uint8_t, 8>{0xDE, 0xAD, 0xBE, 0, 0, 0, 0, 0}));
  ASSERT_EQ(frame.payload().size(), 3U);
  EXPECT_EQ(frame.payload()[2], 0xBE);
}

TEST(CanFrame, MakeFrameWithNineBytesGivesAnInvalidFrameInsteadOfCuttingItShort) {
  const std::array<std::uint8_t, 9> bytes{1, 2, 3, 4, 5, 6, 7, 8, 9};
  const CanFrame frame = make_frame(0x100, bytes);
  EXPECT_FALSE(frame.is_valid());
  EXPECT_EQ(frame.payload().size(), 8U) << "the payload view stays within the 8 data bytes";
}

TEST(CanFrame, SameMessageIgnoresTimestampAndBytesBeyondTheLength) {
  CanFrame a = make_frame(0x10, std::array<std::uint8_t, 2>{0x01, 0x02});
  CanFrame b = a;
  b.timestamp_ns = 12345;
  b.data[5] = 0xAA;  // beyond dlc: not on the wire
  EXPECT_TRUE(carry_same_message(a, b));
  EXPECT_FALSE(a == b) << "operator== compares every field";
  b.data[1] = 0x03;
  EXPECT_FALSE(carry_same_message(a, b));
  b = a;
  b.dlc = 3;
  EXPECT_FALSE(carry_same_message(a, b)) << "a different length is a different message";
}

}  // namespace
}  // namespace hal::can
