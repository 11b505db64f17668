// PlantLink over the in-process bus, seen from the plant's side: the same receive rules as the
// controller's link (every rejection counted by reason, foreign identifiers in the listened
// blocks included), SYNCs lost on the way counted from counter gaps, the sensor queue flushed
// early rather than dropped, status after the queued sensors, and wait_for_input's deadline.
#include <chrono>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "tests/hal_link/linked_nodes.hpp"
#include "tests/support/port_printing.hpp"

namespace hal::link::testing {
namespace {

using hal::io::FaultCode;
using hal::io::PlantInputs;

constexpr std::int64_t kMs = 1'000'000;

/// A reading every field of which the DBC can carry (θ3 = 0, the default, cannot: its range
/// is [−2.85, −0.25] rad).
hal::io::SensorReading valid_reading() {
  hal::io::SensorReading r;
  r.theta_rad << 0.2, -1.5, -1.2;
  return r;
}

/// CylinderCommand assembled by hand: counter in bits 8..11, the three s17 set-points (16 N
/// per bit) in bits 12..28, 29..45 and 46..62, Intel order, 8 bytes, CRC over data ID 0x1100.
can::CanFrame command_by_hand(std::uint8_t counter, std::int32_t raw_boom, std::int32_t raw_arm,
                              std::int32_t raw_bucket) {
  const auto field = [](std::int32_t raw) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(raw)) & 0x1FFFFU;
  };
  const std::uint64_t word =
      (std::uint64_t{counter} & 0xFU) << 8 | field(raw_boom) << 12 | field(raw_arm) << 29 | field(raw_bucket) << 46;
  return protected_frame(0x100, 0x1100,
                         {static_cast<std::uint8_t>(word >> 8), static_cast<std::uint8_t>(word >> 16),
                          static_cast<std::uint8_t>(word >> 24), static_cast<std::uint8_t>(word >> 32),
                          static_cast<std::uint8_t>(word >> 40), static_cast<std::uint8_t>(word >> 48),
                          static_cast<std::uint8_t>(word >> 56)});
}

TEST(PlantLink, TheHandBuiltCommandIsTheWorkedExampleOfTheProtocol) {
  // docs/PROTOCOL.md: 100 000 N, −50 000 N, 1600 N, counter 5 → raw 6250, −3125, 100.
  EXPECT_EQ(hex(command_by_hand(5, 6250, -3125, 100)), "58A58661793E1900");
}

TEST(PlantLink, EveryBadFrameIsRejectedAndCountedUnderItsOwnReason) {
  LinkedNodes nodes;
  const RejectionCounters& rj = nodes.plant.rejections();
  PlantInputs in;
  const can::CanFrame good0 = command_by_hand(0, 6250, -3125, 100);

  can::CanFrame corrupted = good0;
  corrupted.data[3] ^= 0x10U;  // a payload bit: the CRC no longer matches
  nodes.inject(corrupted);
  nodes.plant.drain(in);
  EXPECT_FALSE(in.command_received);
  EXPECT_EQ(rj.bad_crc, 1U);
  EXPECT_EQ(in.last_rejection, FaultCode::bad_crc);
  EXPECT_EQ(in.rejected_frames, 1U);

  nodes.inject(good0);
  nodes.inject(good0);  // stale: the same counter again
  nodes.plant.drain(in);
  EXPECT_TRUE(in.command_received) << "the first copy is genuine";
  EXPECT_EQ(in.command_N(0), 100000.0);
  EXPECT_EQ(rj.bad_counter, 1U);
  EXPECT_EQ(in.last_rejection, FaultCode::bad_counter);

  nodes.inject(protected_frame(0x080, 0x1080, {0x00, 0x01, 0x00}));  // a SYNC of 4 bytes, not 6
  nodes.plant.drain(in);
  EXPECT_EQ(in.syncs_received, 0);
  EXPECT_EQ(rj.wrong_length, 1U);

  // Boom set-point raw 65 000 = 1 040 000 N, beyond the DBC's 1 MN; good CRC, next counter.
  nodes.inject(command_by_hand(1, 65000, 0, 0));
  nodes.plant.drain(in);
  EXPECT_FALSE(in.command_received);
  EXPECT_EQ(rj.out_of_range, 1U);
  EXPECT_EQ(in.last_rejection, FaultCode::value_out_of_range);

  // Foreign identifiers inside the plant's blocks: 0x0F0 (nobody's) and 0x711 (a PlantStatus,
  // from a second plant).
  nodes.inject(protected_frame(0x0F0, 0x10F0, {0x00, 0x00}));
  nodes.inject(protected_frame(0x711, 0x1711, {0, 0, 0, 0, 0, 0, 0}));
  nodes.plant.drain(in);
  EXPECT_EQ(rj.foreign_id, 2U);
  EXPECT_EQ(in.last_rejection, FaultCode::none) << "a foreign frame has no rejection code of its own";

  // Outside the blocks: filtered before the link.
  nodes.inject(protected_frame(0x400, 0x1400, {0x00, 0x00}));
  nodes.plant.drain(in);
  EXPECT_EQ(in.rejected_frames, 6U);
  EXPECT_EQ(rj.bad_crc, 1U);
  EXPECT_EQ(rj.bad_counter, 1U);
  EXPECT_EQ(rj.wrong_length, 1U);
  EXPECT_EQ(rj.out_of_range, 1U);
  EXPECT_EQ(rj.foreign_id, 2U);
  EXPECT_EQ(rj.total(), 6U);
}

TEST(PlantLink, SyncsLostOnTheWayAreCountedFromCounterGaps) {
  LinkedNodes nodes;
  PlantInputs in;
  nodes.controller.send_syncs(1, 2);
  nodes.controller.flush();
  nodes.controller_bus.drop_next_sent(2);
  nodes.controller.send_syncs(3, 4);  // lost on the wire
  nodes.controller.flush();
  nodes.controller.send_syncs(5, 6);
  nodes.controller.flush();
  nodes.plant.drain(in);
  EXPECT_EQ(in.syncs_received, 4);
  EXPECT_EQ(in.last_sync_tick, 6U);
  EXPECT_EQ(in.lost_frames, 2U) << "SYNC counters 0, 1, then 4: two frames lost";
  EXPECT_EQ(in.rejected_frames, 0U);
  EXPECT_EQ(nodes.controller.sends().sent, 6U) << "the sender cannot know";
}

TEST(PlantLink, AFullSensorQueueIsFlushedEarlyAndNothingIsDropped) {
  // The queue holds 48 frames, 16 sets of 3: the 17th set flushes the first 16.
  LinkedNodes nodes;
  for (std::uint64_t k = 0; k < 16; ++k) nodes.plant.send_sensors(valid_reading(), k);
  EXPECT_TRUE(nodes.recorded().empty()) << "queued until flush()";
  nodes.plant.send_sensors(valid_reading(), 16);
  EXPECT_EQ(nodes.recorded().size(), 48U);
  nodes.plant.flush();
  EXPECT_EQ(nodes.recorded().size(), 3U);
  EXPECT_EQ(nodes.plant.sends().sent, 51U);
  for (std::uint64_t k = 0; k <= 16; ++k) {
    hal::io::SensorSnapshot s;
    ASSERT_EQ(nodes.controller.read_next_sensor_set(s, nodes.clock.peek_ns() + kMs, nodes.clock.peek_ns(), k),
              hal::io::SensorSetStatus::complete)
        << "set " << k;
    EXPECT_EQ(s.reading.source_tick, static_cast<std::int64_t>(k));
  }
}

TEST(PlantLink, StatusGoesOutAfterTheSensorsQueuedBeforeIt) {
  LinkedNodes nodes;
  nodes.plant.send_sensors(valid_reading(), 0);
  nodes.plant.send_status({hal::io::PlantState::running, FaultCode::none, 0, 0, 0});
  EXPECT_TRUE(nodes.recorded().empty()) << "the status is queued too";
  nodes.plant.flush();
  const std::vector<can::CanFrame> frames = nodes.recorded();
  ASSERT_EQ(frames.size(), 4U);
  EXPECT_EQ(frames[0].id, 0x182);
  EXPECT_EQ(frames[1].id, 0x183);
  EXPECT_EQ(frames[2].id, 0x181);
  EXPECT_EQ(frames[3].id, 0x711);
}

TEST(PlantLink, WaitForInputReturnsOnAFrameOrAtItsDeadline) {
  LinkedNodes nodes;
  nodes.controller.send_syncs(0, 0);
  nodes.controller.flush();
  EXPECT_TRUE(nodes.plant.wait_for_input(nodes.clock.peek_ns() + 5 * kMs, nodes.clock.peek_ns()))
      << "a frame is waiting";
  PlantInputs in;
  nodes.plant.drain(in);
  EXPECT_EQ(in.syncs_received, 1);

  EXPECT_FALSE(nodes.plant.wait_for_input(nodes.clock.peek_ns() - 1, nodes.clock.peek_ns())) << "deadline passed";
  // Nothing comes: the bus is waited on for what remains until the deadline (in real time:
  // the virtual bus waits on a condition variable), then false.
  const std::int64_t deadline = nodes.clock.peek_ns() + 3 * kMs;
  const auto started = std::chrono::steady_clock::now();
  EXPECT_FALSE(nodes.plant.wait_for_input(deadline, nodes.clock.peek_ns()));
  EXPECT_GE(std::chrono::steady_clock::now() - started, std::chrono::milliseconds(3));
}

}  // namespace
}  // namespace hal::link::testing
