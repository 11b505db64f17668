// MessageReceiver: E2E check and DBC range check in one call, every outcome counted.
#include "hal/protocol/message_receiver.hpp"

#include <cstdint>
#include <gtest/gtest.h>
#include <span>
#include <string>

#include "dbc_reader.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "reference_codec.hpp"

namespace {

using hal::protocol::CodecStatus;
using hal::protocol::E2eStatus;
using hal::protocol::EncoderBoomArm;
using hal::protocol::MessageReceiver;
using hal::protocol::PackedFrame;

static_assert(hal::protocol::GeneratedMessage<EncoderBoomArm>);
static_assert(!hal::protocol::GeneratedMessage<int>);

EncoderBoomArm angles(double theta2_rad, double theta3_rad) {
  EncoderBoomArm msg{};
  msg.theta2_rad = theta2_rad;
  msg.theta3_rad = theta3_rad;
  return msg;
}

/// A correctly protected EncoderBoomArm frame whose Theta2 field holds `raw`, written through
/// the test's own DBC reading (so the test does not assume the layout).
hal_protocol_test::Frame frame_with_theta2_raw(std::int64_t raw, std::uint8_t counter) {
  static const hal_protocol_test::DbcFile dbc = hal_protocol_test::read_dbc(EXCAVATOR_DBC_PATH);
  const hal_protocol_test::DbcMessage& message = *dbc.message("EncoderBoomArm");
  hal_protocol_test::Frame frame = hal_protocol_test::reference_frame(message, {0, 150000}, counter);
  hal_protocol_test::put_raw(frame, *message.signal("Theta2"), raw);
  frame[0] = hal::protocol::e2e_crc(EncoderBoomArm::kE2eDataId,
                                    std::span<const std::uint8_t>(frame.data(), EncoderBoomArm::kDlc));
  return frame;
}

TEST(MessageReceiver, GoodFramesInSequenceAreUsableAndDecoded) {
  MessageReceiver<EncoderBoomArm> rx(1, 3);
  std::uint8_t counter = 0;
  for (std::uint64_t tick = 0; tick < 40; ++tick) {
    const double theta2_rad = 0.01 * static_cast<double>(tick);
    const PackedFrame packed = pack(angles(theta2_rad, -1.5), counter);
    counter = hal::protocol::e2e_next_counter(counter);
    const auto received = rx.receive(packed.payload(), tick);
    ASSERT_TRUE(received.usable()) << "tick " << tick;
    EXPECT_EQ(received.e2e, tick == 0U ? E2eStatus::initial : E2eStatus::ok);
    // On the 1e-5 rad grid, so back within half a step.
    EXPECT_NEAR(received.msg.theta2_rad, theta2_rad, 0.5e-5);
    EXPECT_NEAR(received.msg.theta3_rad, -1.5, 0.5e-5);
    EXPECT_FALSE(rx.timed_out(tick));
  }
  EXPECT_EQ(rx.e2e_counters().accepted(), 40U);
  EXPECT_EQ(rx.rejected_frames(), 0U);
}

TEST(MessageReceiver, ValueBeyondItsLimitsPassesE2eButIsNotUsable) {
  MessageReceiver<EncoderBoomArm> rx(1, 3);
  ASSERT_TRUE(rx.receive(pack(angles(0.2, -1.5), 0).payload(), 0).usable());
  // Theta2's limits are +-1.2 rad = raw +-120000; the 18-bit field reaches +-131071.
  const auto beyond = frame_with_theta2_raw(120001, 1);
  const auto received = rx.receive(std::span<const std::uint8_t>(beyond.data(), EncoderBoomArm::kDlc), 1);
  EXPECT_EQ(received.e2e, E2eStatus::ok);
  EXPECT_EQ(received.codec.status, CodecStatus::out_of_range);
  EXPECT_EQ(received.codec.signal_mask, 1U) << "Theta2 is payload signal 0";
  EXPECT_FALSE(received.usable());
  EXPECT_DOUBLE_EQ(received.msg.theta2_rad, 1.20001) << "decoded anyway, for the fault log";
  EXPECT_EQ(rx.out_of_range_frames(), 1U);
  EXPECT_EQ(rx.rejected_frames(), 1U);

  const auto at_limit = frame_with_theta2_raw(-120000, 2);
  EXPECT_TRUE(rx.receive(std::span<const std::uint8_t>(at_limit.data(), EncoderBoomArm::kDlc), 2).usable());
}

TEST(MessageReceiver, E2eRejectionsAreNotDecodedAndAreCounted) {
  MessageReceiver<EncoderBoomArm> rx(1, 3);
  const PackedFrame first = pack(angles(0.2, -1.5), 0);
  ASSERT_TRUE(rx.receive(first.payload(), 0).usable());

  const auto repeated = rx.receive(first.payload(), 1);
  EXPECT_EQ(repeated.e2e, E2eStatus::repeated);
  EXPECT_FALSE(repeated.usable());
  EXPECT_EQ(repeated.msg.theta2_rad, 0.0) << "a rejected frame is not decoded";

  PackedFrame corrupted = pack(angles(0.3, -1.5), 1);
  corrupted.data[4] = static_cast<std::uint8_t>(corrupted.data[4] ^ 0x40U);
  EXPECT_EQ(rx.receive(corrupted.payload(), 1).e2e, E2eStatus::bad_crc);

  const PackedFrame bucket = pack(hal::protocol::EncoderBucket{}, 1);
  EXPECT_EQ(rx.receive(bucket.payload(), 1).e2e, E2eStatus::wrong_length) << "DLC 4, not 6";

  EXPECT_EQ(rx.rejected_frames(), 3U);
  EXPECT_EQ(rx.e2e_counters().repeated, 1U);
  EXPECT_EQ(rx.e2e_counters().bad_crc, 1U);
  EXPECT_EQ(rx.e2e_counters().wrong_length, 1U);
  EXPECT_EQ(rx.out_of_range_frames(), 0U);
  EXPECT_TRUE(rx.timed_out(4)) << "only rejections since tick 0";
}

}  // namespace
