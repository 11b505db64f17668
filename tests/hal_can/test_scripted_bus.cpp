// ScriptedBus: scripted frames released by the node's sends and by the virtual clock, in script
// order, through the node's filter; waits that move the clock instead of blocking; the record
// of sent frames, its capacity, and no heap allocation in send/receive/wait.
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "hal/can/scripted_bus.hpp"
#include "hal/os/allocation_counter.hpp"
#include "tests/hal_can/status_printing.hpp"

namespace hal::can {
namespace {

CanFrame frame(std::uint16_t id, std::initializer_list<std::uint8_t> bytes) {
  return make_frame(id, std::span<const std::uint8_t>(bytes.begin(), bytes.size()));
}

std::vector<std::uint16_t> drain_ids(CanBus& bus) {
  std::vector<std::uint16_t> ids;
  CanFrame received;
  while (bus.receive(received) == ReceiveStatus::frame) ids.push_back(received.id);
  return ids;
}

TEST(ScriptedBus, ReleasesAFrameOnlyAfterTheNodeSentWhatItAnswers) {
  ScriptedBus bus(IdFilter::all(), 8);
  bus.script(frame(0x181, {1}), 0, 0);  // available at once
  bus.script(frame(0x182, {2}), 1, 0);  // an answer to the node's first frame
  bus.script(frame(0x183, {3}), 2, 0);  // to its second
  EXPECT_EQ(drain_ids(bus), (std::vector<std::uint16_t>{0x181}));
  ASSERT_EQ(bus.send(frame(0x080, {0})), SendStatus::ok);
  EXPECT_EQ(drain_ids(bus), (std::vector<std::uint16_t>{0x182}));
  ASSERT_EQ(bus.send(frame(0x080, {1})), SendStatus::ok);
  EXPECT_EQ(drain_ids(bus), (std::vector<std::uint16_t>{0x183}));
  EXPECT_EQ(bus.frames_left(), 0U);
}

TEST(ScriptedBus, KeepsScriptOrderEvenWhenALaterFrameIsReleasedFirst) {
  ScriptedBus bus(IdFilter::all(), 8);
  bus.script(frame(0x181, {1}), 1, 0);
  bus.script(frame(0x182, {2}), 0, 0);  // released, but behind a frame that is not
  EXPECT_TRUE(drain_ids(bus).empty());
  ASSERT_EQ(bus.send(frame(0x080, {0})), SendStatus::ok);
  EXPECT_EQ(drain_ids(bus), (std::vector<std::uint16_t>{0x181, 0x182}));
}

TEST(ScriptedBus, PassesOverFramesItsFilterRefusesWithoutCountingThem) {
  ScriptedBus bus(IdFilter::only({0x181}).value(), 8);
  bus.script(frame(0x100, {1}), 0, 0);
  bus.script(frame(0x181, {2}), 0, 0);
  EXPECT_EQ(drain_ids(bus), (std::vector<std::uint16_t>{0x181}));
  EXPECT_EQ(bus.health().frames_received, 1U);
  EXPECT_EQ(bus.health().frames_ignored, 0U);
}

TEST(ScriptedBus, ReleasesByTimeAndAWaitMovesTheClockToTheFrame) {
  ScriptedBus bus(IdFilter::all(), 8);
  bus.set_time_ns(1'000);
  bus.script(frame(0x181, {1}), 0, 5'000);
  EXPECT_TRUE(drain_ids(bus).empty());
  // The frame comes within the wait: the clock moves to it, not to the end of the wait.
  EXPECT_EQ(bus.wait_readable(10'000), WaitStatus::readable);
  EXPECT_EQ(bus.now_ns(), 5'000);
  CanFrame received;
  ASSERT_EQ(bus.receive(received), ReceiveStatus::frame);
  EXPECT_EQ(received.timestamp_ns, 5'000);
}

TEST(ScriptedBus, AWaitForAnAnswerTheScriptDoesNotHoldTimesOutAfterTheWholeTimeout) {
  ScriptedBus bus(IdFilter::all(), 8);
  bus.set_time_ns(2'000);
  bus.script(frame(0x181, {1}), 1, 0);  // needs a send first
  EXPECT_EQ(bus.wait_readable(200'000), WaitStatus::timeout);
  EXPECT_EQ(bus.now_ns(), 202'000);
  bus.script(frame(0x182, {1}), 0, 900'000);  // beyond the next wait
  EXPECT_EQ(bus.wait_readable(0), WaitStatus::timeout);
  EXPECT_EQ(bus.now_ns(), 202'000);
}

TEST(ScriptedBus, TheClockNeverGoesBack) {
  ScriptedBus bus(IdFilter::all(), 8);
  bus.set_time_ns(7'000);
  bus.set_time_ns(3'000);
  EXPECT_EQ(bus.now_ns(), 7'000);
}

TEST(ScriptedBus, RecordsSentFramesWithTheClockAndRefusesBeyondItsCapacity) {
  ScriptedBus bus(IdFilter::all(), 2);
  bus.set_time_ns(42);
  ASSERT_EQ(bus.send(frame(0x100, {1, 2})), SendStatus::ok);
  ASSERT_EQ(bus.send(frame(0x710, {3})), SendStatus::ok);
  EXPECT_EQ(bus.send(frame(0x080, {4})), SendStatus::tx_buffer_full);
  CanFrame invalid = frame(0x100, {1});
  invalid.id = 0x800;
  EXPECT_EQ(bus.send(invalid), SendStatus::invalid_frame);
  ASSERT_EQ(bus.sent_frames().size(), 2U);
  EXPECT_TRUE(carry_same_message(bus.sent_frames()[0], frame(0x100, {1, 2})));
  EXPECT_EQ(bus.sent_frames()[1].timestamp_ns, 42);
  EXPECT_EQ(bus.health().frames_sent, 2U);
  EXPECT_EQ(bus.health().tx_dropped, 2U);
}

TEST(ScriptedBus, SendReceiveAndWaitAllocateNothing) {
  ScriptedBus bus(IdFilter::all(), 64);
  for (std::uint8_t i = 0; i < 32; ++i) bus.script(frame(0x181, {i}), i, 0);
  const std::uint64_t before = os::heap_allocations();
  CanFrame received;
  for (std::uint8_t i = 0; i < 32; ++i) {
    static_cast<void>(bus.send(frame(0x080, {i})));
    static_cast<void>(bus.wait_readable(1'000));
    static_cast<void>(bus.receive(received));
  }
  EXPECT_EQ(os::heap_allocations() - before, 0U);
  EXPECT_EQ(bus.frames_left(), 0U);
}

}  // namespace
}  // namespace hal::can
