// FrameRing: first in, first out across the wrap-around; full and empty leave things unchanged.
#include <gtest/gtest.h>

#include "hal/can/frame_ring.hpp"

namespace hal::can {
namespace {

CanFrame frame_with_id(std::uint16_t id) {
  CanFrame frame;
  frame.id = id;
  return frame;
}

TEST(FrameRing, KeepsOrderAcrossManyWrapArounds) {
  FrameRing ring(3);
  std::uint16_t next_in = 0;
  std::uint16_t next_out = 0;
  // Two in, one out, repeatedly, then drain: the head and tail indices wrap many times.
  for (int round = 0; round < 50; ++round) {
    if (ring.size() + 2 > ring.capacity()) {
      CanFrame out;
      ASSERT_TRUE(ring.pop(out));
      EXPECT_EQ(out.id, next_out++);
    }
    ASSERT_TRUE(ring.push(frame_with_id(next_in++)));
    ASSERT_TRUE(ring.push(frame_with_id(next_in++)));
    CanFrame out;
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out.id, next_out++);
  }
  CanFrame out;
  while (ring.pop(out)) EXPECT_EQ(out.id, next_out++);
  EXPECT_EQ(next_out, next_in) << "every frame pushed came out once";
}

TEST(FrameRing, PushOnAFullRingFailsAndKeepsTheOldFrames) {
  FrameRing ring(2);
  ASSERT_TRUE(ring.push(frame_with_id(1)));
  ASSERT_TRUE(ring.push(frame_with_id(2)));
  EXPECT_TRUE(ring.full());
  EXPECT_FALSE(ring.push(frame_with_id(3)));
  CanFrame out;
  ASSERT_TRUE(ring.pop(out));
  EXPECT_EQ(out.id, 1);
  ASSERT_TRUE(ring.pop(out));
  EXPECT_EQ(out.id, 2);
}

TEST(FrameRing, PopOnAnEmptyRingFailsAndLeavesTheFrameAlone) {
  FrameRing ring(1);
  CanFrame out = frame_with_id(0x55);
  EXPECT_FALSE(ring.pop(out));
  EXPECT_EQ(out.id, 0x55);
}

TEST(FrameRing, ZeroCapacityStillHoldsOneFrame) {
  FrameRing ring(0);
  EXPECT_EQ(ring.capacity(), 1U);
  EXPECT_TRUE(ring.push(frame_with_id(7)));
  EXPECT_FALSE(ring.push(frame_with_id(8)));
}

}  // namespace
}  // namespace hal::can
