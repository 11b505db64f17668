// FaultInjectingBus over the virtual bus: lost, corrupted and refused frames happen exactly as
// armed, and the decorated node's counters tell the truth about them.
#include <gtest/gtest.h>
#include <vector>

#include "hal/can/fault_injecting_bus.hpp"
#include "hal/can/virtual_bus.hpp"
#include "tests/hal_can/status_printing.hpp"

namespace hal::can {
namespace {

CanFrame numbered(std::uint8_t n) { return make_frame(0x111, std::array<std::uint8_t, 3>{n, 0xA0, 0x0B}); }

std::vector<std::uint8_t> received_numbers(CanBus& bus) {
  std::vector<std::uint8_t> numbers;
  CanFrame frame;
  while (bus.receive(frame) == ReceiveStatus::frame) numbers.push_back(frame.data[0]);
  return numbers;
}

class FaultInjectingBusTest : public ::testing::Test {
 protected:
  VirtualBus bus;
  VirtualBusEndpoint sender_endpoint{bus, IdFilter::all(), 16};
  VirtualBusEndpoint receiver_endpoint{bus, IdFilter::all(), 16};
  FaultInjectingBus sender{sender_endpoint};
  FaultInjectingBus receiver{receiver_endpoint};
};

TEST_F(FaultInjectingBusTest, DroppedSendsLookSentToTheSenderAndNeverArrive) {
  sender.drop_next_sent(2);
  for (std::uint8_t n = 1; n <= 5; ++n) EXPECT_EQ(sender.send(numbered(n)), SendStatus::ok);
  EXPECT_EQ(received_numbers(receiver), (std::vector<std::uint8_t>{3, 4, 5}));
  EXPECT_EQ(sender.injected().sent_dropped, 2U);
  EXPECT_EQ(sender.health().frames_sent, 5U) << "the sender's controller did transmit all five";
}

TEST_F(FaultInjectingBusTest, DroppedReceptionsAreNotSeenAndNotCountedAsReceived) {
  for (std::uint8_t n = 1; n <= 4; ++n) ASSERT_EQ(sender.send(numbered(n)), SendStatus::ok);
  receiver.drop_next_received(1);
  EXPECT_EQ(received_numbers(receiver), (std::vector<std::uint8_t>{2, 3, 4}));
  EXPECT_EQ(receiver.health().frames_received, 3U);
  EXPECT_EQ(receiver.injected().received_dropped, 1U);
}

TEST_F(FaultInjectingBusTest, CorruptionFlipsExactlyTheArmedBitsOfTheArmedNumberOfFrames) {
  sender.corrupt_next_sent(1, 0x81, 2);
  for (std::uint8_t n = 1; n <= 3; ++n) ASSERT_EQ(sender.send(numbered(n)), SendStatus::ok);
  std::vector<std::uint8_t> second_bytes;
  CanFrame frame;
  while (receiver.receive(frame) == ReceiveStatus::frame) second_bytes.push_back(frame.data[1]);
  // 0xA0 ^ 0x81 = 0x21 for the first two frames, the third passes untouched.
  EXPECT_EQ(second_bytes, (std::vector<std::uint8_t>{0x21, 0x21, 0xA0}));
  EXPECT_EQ(sender.injected().sent_corrupted, 2U);
}

TEST_F(FaultInjectingBusTest, CorruptionWaitsForAFrameLongEnoughToHaveTheByte) {
  receiver.corrupt_next_received(2, 0xFF);
  ASSERT_EQ(sender.send(make_frame(0x111, std::array<std::uint8_t, 1>{0x01})), SendStatus::ok);
  ASSERT_EQ(sender.send(numbered(7)), SendStatus::ok);
  CanFrame short_frame;
  CanFrame long_frame;
  ASSERT_EQ(receiver.receive(short_frame), ReceiveStatus::frame);
  ASSERT_EQ(receiver.receive(long_frame), ReceiveStatus::frame);
  EXPECT_EQ(short_frame.dlc, 1);
  EXPECT_EQ(short_frame.data[0], 0x01);
  EXPECT_EQ(long_frame.data[2], 0x0B ^ 0xFF);
  EXPECT_EQ(receiver.injected().received_corrupted, 1U);
}

TEST_F(FaultInjectingBusTest, FailedSendsReturnTheArmedStatusAndCountAsDropped) {
  sender.fail_next_sends(2, SendStatus::tx_buffer_full);
  EXPECT_EQ(sender.send(numbered(1)), SendStatus::tx_buffer_full);
  EXPECT_EQ(sender.send(numbered(2)), SendStatus::tx_buffer_full);
  EXPECT_EQ(sender.send(numbered(3)), SendStatus::ok);
  EXPECT_EQ(received_numbers(receiver), (std::vector<std::uint8_t>{3}));
  const BusHealth health = sender.health();
  EXPECT_EQ(health.tx_dropped, 2U);
  EXPECT_EQ(health.frames_sent, 1U);
}

}  // namespace
}  // namespace hal::can
