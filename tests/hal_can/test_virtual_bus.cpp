// VirtualBus: delivery to every other endpoint, acceptance filters, order, overflow counting,
// virtual-clock timestamps, refusal of invalid frames, injected bus-off, waiting across
// threads, and no heap allocation in send/receive.
#include <array>
#include <cstdint>
#include <gtest/gtest.h>
#include <thread>
#include <vector>

#include "hal/can/virtual_bus.hpp"
#include "hal/os/allocation_counter.hpp"
#include "tests/hal_can/status_printing.hpp"

namespace hal::can {
namespace {

CanFrame frame(std::uint16_t id, std::initializer_list<std::uint8_t> bytes) {
  return make_frame(id, std::span<const std::uint8_t>(bytes.begin(), bytes.size()));
}

IdFilter only(std::initializer_list<std::uint16_t> ids) { return IdFilter::only(ids).value(); }

std::vector<CanFrame> drain(CanBus& bus) {
  std::vector<CanFrame> frames;
  CanFrame received;
  while (bus.receive(received) == ReceiveStatus::frame) frames.push_back(received);
  return frames;
}

TEST(VirtualBus, DeliversToEveryOtherEndpointButNotBackToTheSender) {
  VirtualBus bus;
  VirtualBusEndpoint controller(bus, IdFilter::all(), 8);
  VirtualBusEndpoint plant(bus, IdFilter::all(), 8);
  VirtualBusEndpoint recorder(bus, IdFilter::all(), 8);
  EXPECT_EQ(bus.endpoint_count(), 3U);

  const CanFrame sent = frame(0x120, {0x11, 0x22, 0x33});
  ASSERT_EQ(controller.send(sent), SendStatus::ok);

  for (VirtualBusEndpoint* receiver : {&plant, &recorder}) {
    const std::vector<CanFrame> got = drain(*receiver);
    ASSERT_EQ(got.size(), 1U);
    EXPECT_TRUE(carry_same_message(got[0], sent));
  }
  CanFrame own;
  EXPECT_EQ(controller.receive(own), ReceiveStatus::empty) << "no loopback to the sender";
  EXPECT_EQ(controller.health().frames_sent, 1U);
  EXPECT_EQ(plant.health().frames_received, 1U);
  EXPECT_EQ(bus.frames_on_wire(), 1U);
}

TEST(VirtualBus, AcceptanceFiltersDropForeignIdentifiers) {
  VirtualBus bus;
  VirtualBusEndpoint sender(bus, IdFilter::none(), 8);
  VirtualBusEndpoint encoder_reader(bus, only({0x101}), 8);
  VirtualBusEndpoint force_reader(bus, only({0x102, 0x103}), 8);
  for (const std::uint16_t id : std::array<std::uint16_t, 5>{0x101, 0x102, 0x104, 0x103, 0x101}) {
    ASSERT_EQ(sender.send(frame(id, {0x00})), SendStatus::ok);
  }
  std::vector<std::uint16_t> encoder_ids;
  for (const CanFrame& f : drain(encoder_reader)) encoder_ids.push_back(f.id);
  std::vector<std::uint16_t> force_ids;
  for (const CanFrame& f : drain(force_reader)) force_ids.push_back(f.id);
  EXPECT_EQ(encoder_ids, (std::vector<std::uint16_t>{0x101, 0x101}));
  EXPECT_EQ(force_ids, (std::vector<std::uint16_t>{0x102, 0x103}));
  EXPECT_EQ(encoder_reader.health().rx_overflows, 0U) << "a filtered frame is not an overflow";
  EXPECT_EQ(bus.frames_on_wire(), 5U);
}

TEST(VirtualBus, FramesArriveInTheOrderTheyWereSentAcrossSenders) {
  VirtualBus bus;
  VirtualBusEndpoint a(bus, IdFilter::none(), 4);
  VirtualBusEndpoint b(bus, IdFilter::none(), 4);
  VirtualBusEndpoint receiver(bus, IdFilter::all(), 64);
  std::vector<CanFrame> sent;
  for (std::uint8_t i = 0; i < 40; ++i) {
    const CanFrame f = frame(static_cast<std::uint16_t>(0x200 + i % 5), {i, static_cast<std::uint8_t>(i * 3)});
    ASSERT_EQ((i % 2 == 0 ? a : b).send(f), SendStatus::ok);
    sent.push_back(f);
  }
  const std::vector<CanFrame> got = drain(receiver);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_TRUE(carry_same_message(got[i], sent[i])) << "frame " << i;
  }
}

TEST(VirtualBus, AFullReceiverLosesTheNewestFramesAndCountsEveryOne) {
  VirtualBus bus;
  VirtualBusEndpoint sender(bus, IdFilter::none(), 1);
  VirtualBusEndpoint slow(bus, IdFilter::all(), 4);
  VirtualBusEndpoint roomy(bus, IdFilter::all(), 16);
  for (std::uint8_t i = 0; i < 10; ++i) {
    EXPECT_EQ(sender.send(frame(0x300, {i})), SendStatus::ok) << "a full receiver does not stop the sender";
  }
  const std::vector<CanFrame> got = drain(slow);
  ASSERT_EQ(got.size(), 4U);
  for (std::uint8_t i = 0; i < 4; ++i) EXPECT_EQ(got[i].data[0], i) << "the oldest frames are kept";
  const BusHealth health = slow.health();
  EXPECT_EQ(health.rx_overflows, 6U);
  EXPECT_EQ(health.frames_received + health.rx_overflows, 10U) << "every frame is received or counted";
  EXPECT_EQ(drain(roomy).size(), 10U) << "another receiver's overflow costs this one nothing";
  EXPECT_EQ(roomy.health().rx_overflows, 0U);
  EXPECT_EQ(sender.health().frames_sent, 10U);
  EXPECT_EQ(sender.health().tx_dropped, 0U);
}

TEST(VirtualBus, TimestampsComeFromTheVirtualClockAndRepeatExactly) {
  const auto run = [] {
    VirtualBus bus;
    VirtualBusEndpoint sender(bus, IdFilter::none(), 1);
    VirtualBusEndpoint receiver(bus, IdFilter::all(), 8);
    bus.set_time_ns(1'700'000'000'000'000'000);
    EXPECT_EQ(sender.send(frame(0x10, {1})), SendStatus::ok);
    bus.advance_time_ns(1'000'000);  // one 1 ms subinterval
    EXPECT_EQ(sender.send(frame(0x11, {2})), SendStatus::ok);
    EXPECT_EQ(sender.send(frame(0x12, {3})), SendStatus::ok);
    return drain(receiver);
  };
  const std::vector<CanFrame> first = run();
  ASSERT_EQ(first.size(), 3U);
  EXPECT_EQ(first[0].timestamp_ns, 1'700'000'000'000'000'000);
  EXPECT_EQ(first[1].timestamp_ns, 1'700'000'000'001'000'000);
  EXPECT_EQ(first[2].timestamp_ns, 1'700'000'000'001'000'000) << "the clock moves only when told";
  EXPECT_EQ(run(), first) << "the same sends at the same virtual times give identical frames";
}

TEST(VirtualBus, ReceivedFramesHaveZerosBeyondTheirLength) {
  VirtualBus bus;
  VirtualBusEndpoint sender(bus, IdFilter::none(), 1);
  VirtualBusEndpoint receiver(bus, IdFilter::all(), 1);
  CanFrame sent = frame(0x42, {0xAB, 0xCD});
  sent.data[6] = 0xEE;  // stale bytes in the sender's buffer are not on the wire
  ASSERT_EQ(sender.send(sent), SendStatus::ok);
  CanFrame got;
  ASSERT_EQ(receiver.receive(got), ReceiveStatus::frame);
  EXPECT_EQ(got.data, (std::array<std::uint8_t, 8>{0xAB, 0xCD, 0, 0, 0, 0, 0, 0}));
}

TEST(VirtualBus, InvalidFramesAreRefusedCountedAndNeverDelivered) {
  VirtualBus bus;
  VirtualBusEndpoint sender(bus, IdFilter::none(), 1);
  VirtualBusEndpoint receiver(bus, IdFilter::all(), 4);
  CanFrame too_high = frame(0x100, {1});
  too_high.id = 0x800;
  CanFrame too_long = frame(0x100, {1});
  too_long.dlc = 9;
  EXPECT_EQ(sender.send(too_high), SendStatus::invalid_frame);
  EXPECT_EQ(sender.send(too_long), SendStatus::invalid_frame);
  EXPECT_EQ(sender.health().tx_dropped, 2U);
  EXPECT_EQ(sender.health().frames_sent, 0U);
  EXPECT_TRUE(drain(receiver).empty());
  EXPECT_EQ(bus.frames_on_wire(), 0U);
}

TEST(VirtualBus, AnInjectedBusOffStopsSendingUntilTheControllerRestarts) {
  VirtualBus bus;
  VirtualBusEndpoint node(bus, IdFilter::all(), 4);
  VirtualBusEndpoint other(bus, IdFilter::all(), 4);
  node.inject_error_frame(CanErrorFrame{error_class::kBusOff, {}});
  EXPECT_TRUE(node.health().bus_off);
  EXPECT_EQ(node.send(frame(0x1, {1})), SendStatus::bus_off);
  EXPECT_EQ(node.health().tx_dropped, 1U);
  EXPECT_TRUE(drain(other).empty());

  node.inject_error_frame(CanErrorFrame{error_class::kRestarted, {}});
  EXPECT_EQ(node.send(frame(0x1, {2})), SendStatus::ok);
  const BusHealth health = node.health();
  EXPECT_FALSE(health.bus_off);
  EXPECT_EQ(health.error_frames.total, 2U);
  EXPECT_EQ(health.error_frames.bus_off, 1U);
  EXPECT_EQ(health.error_frames.restarted, 1U);
  EXPECT_EQ(drain(other).size(), 1U);
}

TEST(VirtualBus, WaitReadableReportsQueuedFramesAndTimesOutOnAnEmptyQueue) {
  VirtualBus bus;
  VirtualBusEndpoint sender(bus, IdFilter::none(), 1);
  VirtualBusEndpoint receiver(bus, IdFilter::all(), 4);
  EXPECT_EQ(receiver.wait_readable(0), WaitStatus::timeout);
  ASSERT_EQ(sender.send(frame(0x5, {})), SendStatus::ok);
  EXPECT_EQ(receiver.wait_readable(0), WaitStatus::readable);
  EXPECT_EQ(receiver.queued_frames(), 1U);
}

TEST(VirtualBus, WaitReadableWakesWhenAnotherThreadSends) {
  VirtualBus bus;
  VirtualBusEndpoint plant(bus, IdFilter::only({0x050}).value(), 4);
  VirtualBusEndpoint controller(bus, IdFilter::none(), 1);
  std::thread sync_sender([&controller] { EXPECT_EQ(controller.send(frame(0x050, {0x01})), SendStatus::ok); });
  // The limit only keeps a broken bus from hanging the test; the outcome does not depend on it.
  const WaitStatus status = plant.wait_readable(30'000'000'000);
  sync_sender.join();
  EXPECT_EQ(status, WaitStatus::readable);
  CanFrame got;
  EXPECT_EQ(plant.receive(got), ReceiveStatus::frame);
  EXPECT_EQ(got.id, 0x050);
}

TEST(VirtualBus, EndpointsDetachWhenDestroyed) {
  VirtualBus bus;
  VirtualBusEndpoint stays(bus, IdFilter::all(), 2);
  {
    VirtualBusEndpoint leaves(bus, IdFilter::all(), 2);
    EXPECT_EQ(bus.endpoint_count(), 2U);
  }
  EXPECT_EQ(bus.endpoint_count(), 1U);
  VirtualBusEndpoint sender(bus, IdFilter::none(), 1);
  EXPECT_EQ(sender.send(frame(0x9, {9})), SendStatus::ok) << "no dangling endpoint is reached";
  EXPECT_EQ(drain(stays).size(), 1U);
}

TEST(VirtualBus, SendReceiveWaitAndHealthAllocateNothing) {
  ASSERT_TRUE(hal::os::heap_allocations_counted()) << "link excavator_allocation_counter";
  VirtualBus bus;
  VirtualBusEndpoint controller(bus, IdFilter::only({0x101, 0x102}).value(), 16);
  VirtualBusEndpoint plant(bus, IdFilter::only({0x201}).value(), 16);
  const CanFrame command = frame(0x201, {1, 2, 3, 4, 5, 6, 7, 8});
  const CanFrame encoders = frame(0x101, {8, 7, 6, 5, 4, 3, 2, 1});
  std::uint64_t frames_moved = 0;
  const std::uint64_t before = hal::os::heap_allocations();
  for (int tick = 0; tick < 1000; ++tick) {
    bus.advance_time_ns(1'000'000);
    frames_moved += controller.send(command) == SendStatus::ok ? 1U : 0U;
    frames_moved += plant.send(encoders) == SendStatus::ok ? 1U : 0U;
    CanFrame received;
    while (plant.receive(received) == ReceiveStatus::frame) ++frames_moved;
    while (controller.receive(received) == ReceiveStatus::frame) ++frames_moved;
    frames_moved += plant.wait_readable(0) == WaitStatus::timeout ? 1U : 0U;
    frames_moved += controller.health().frames_received > 0 ? 1U : 0U;
  }
  const std::uint64_t after = hal::os::heap_allocations();
  EXPECT_EQ(after - before, 0U) << "heap allocations during 1000 ticks of bus traffic";
  EXPECT_EQ(frames_moved, 6000U) << "the loop really moved the frames it was meant to";
}

}  // namespace
}  // namespace hal::can
