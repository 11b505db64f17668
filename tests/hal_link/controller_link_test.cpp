// ControllerLink and PlantLink over the in-process bus, seen from the controller's side: a
// sensor set arrives complete with the values the DBC's scale implies; commands, SYNCs and
// status frames reach the plant; every bad frame is rejected and counted under its own reason;
// lost frames are counted from counter gaps; readings of two subintervals are never mixed; and
// read_next_sensor_set() ends complete, skipped or on its deadline (docs/PROTOCOL.md,
// "Receiver reactions"; docs/RUNTIME.md, "Lockstep"). Expected values are worked out by hand
// from hal/excavator.dbc in each test.
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "hal/can/error_frame.hpp"
#include "tests/hal_link/linked_nodes.hpp"
#include "tests/support/port_printing.hpp"

namespace hal::link::testing {
namespace {

using hal::io::FaultCode;
using hal::io::PlantState;
using hal::io::SensorReading;
using hal::io::SensorSetStatus;
using hal::io::SensorSnapshot;

constexpr std::int64_t kMs = 1'000'000;

SensorReading reading(double theta2, double theta3, double theta4, double tangential_N, double normal_N) {
  SensorReading r;
  r.theta_rad << theta2, theta3, theta4;
  r.bucket_force.tangential_N = tangential_N;
  r.bucket_force.normal_N = normal_N;
  return r;
}

/// A distinct, in-range reading for subinterval `k` (θ2 = 0.1 + k·0.001 rad, on the 1e-5 grid).
SensorReading reading_of(std::uint64_t k) {
  const double step = static_cast<double>(k);
  return reading(0.1 + 0.001 * step, -1.5, -1.2, 1000.0 + 10.0 * step, -500.0);
}

/// The plant sends the set of subinterval `k`.
void plant_sends(LinkedNodes& nodes, std::uint64_t k) {
  nodes.plant.send_sensors(reading_of(k), k);
  nodes.plant.flush();
}

const can::CanFrame* find(const std::vector<can::CanFrame>& frames, std::uint16_t id) {
  for (const can::CanFrame& f : frames) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

TEST(ControllerLink, ASensorSetArrivesCompleteWithTheValuesTheDbcScaleImplies) {
  LinkedNodes nodes;
  // raw = round((physical − offset)/scale), half away from zero; received = raw·scale + offset:
  //   θ2 = 0.123456789 rad      → 12345.6789  → 12346  → 0.12346 rad
  //   θ3 = −1.5000049 rad       → 135999.51   → 136000 → −2.86 + 1.36000 = −1.5 rad
  //   θ4 = −1.2345678 rad       → 251543.22   → 251543 → −3.75 + 2.51543 = −1.23457 rad
  //   F_t = 12345.6 N (10 N)    → 1234.56     → 1235   → 12350 N
  //   F_n = −7654.4 N           → −765.44     → −765   → −7650 N
  nodes.plant.send_sensors(reading(0.123456789, -1.5000049, -1.2345678, 12345.6, -7654.4), 0);
  nodes.plant.flush();
  SensorSnapshot s;
  nodes.controller.read_sensors(s);
  EXPECT_TRUE(s.complete);
  EXPECT_TRUE(s.ever_complete);
  EXPECT_NEAR(s.reading.theta_rad(0), 0.12346, 1e-12);
  EXPECT_NEAR(s.reading.theta_rad(1), -1.5, 1e-12);
  EXPECT_NEAR(s.reading.theta_rad(2), -1.23457, 1e-12);
  EXPECT_NEAR(s.reading.bucket_force.tangential_N, 12350.0, 1e-9);
  EXPECT_NEAR(s.reading.bucket_force.normal_N, -7650.0, 1e-9);
  EXPECT_EQ(s.reading.source_tick, 0);
  EXPECT_EQ(s.rejected_frames, 0U);
  EXPECT_EQ(s.lost_frames, 0U);
  EXPECT_EQ(s.last_rejection, FaultCode::none);
  EXPECT_FALSE(s.plant_status_seen) << "no PlantStatus was sent";
  EXPECT_FALSE(s.bus_off);

  // Completeness is per read: nothing new, nothing complete; the values stay.
  nodes.controller.read_sensors(s);
  EXPECT_FALSE(s.complete);
  EXPECT_TRUE(s.ever_complete);
  EXPECT_NEAR(s.reading.theta_rad(0), 0.12346, 1e-12);
}

TEST(ControllerLink, TheEncoderFrameOnTheWireIsTheWorkedExampleOfTheProtocol) {
  // docs/PROTOCOL.md: θ2 = 0.25 rad, θ3 = −1.5 rad with counter 15 is 181#AF8F1A06D084. The
  // plant's frames of subinterval 15 carry counter 15.
  LinkedNodes nodes;
  nodes.plant.send_sensors(reading(0.25, -1.5, -1.2, 0.0, 0.0), 15);
  nodes.plant.flush();
  const std::vector<can::CanFrame> frames = nodes.recorded();
  ASSERT_EQ(frames.size(), 3U);
  const can::CanFrame* boom_arm = find(frames, 0x181);
  ASSERT_NE(boom_arm, nullptr);
  EXPECT_EQ(hex(*boom_arm), "AF8F1A06D084");
  EXPECT_EQ(hex(encoder_boom_arm_by_hand(15, 25000, 136000)), "AF8F1A06D084") << "the test's own frame builder";
  for (const can::CanFrame& f : frames) EXPECT_EQ(f.data[1] & 0x0FU, 15U) << "counter of frame " << f.id;
  EXPECT_EQ(frames.back().id, 0x181) << "boom/arm goes last (plant_link.cpp)";
}

TEST(ControllerLink, CommandsSyncsAndStatusReachThePlant) {
  LinkedNodes nodes;
  // Quantisation at 16 N: 1000.3 N → 62.52 → 63 → 1008 N; 8 N → 0.5 → 1 (half away from zero)
  // → 16 N; −7.9 N → −0.49 → 0 N.
  nodes.controller.send_command({1000.3, 8.0, -7.9});
  nodes.controller.flush();
  hal::io::PlantInputs in;
  nodes.plant.drain(in);
  ASSERT_TRUE(in.command_received);
  EXPECT_EQ(in.command_N(0), 1008.0);
  EXPECT_EQ(in.command_N(1), 16.0);
  EXPECT_EQ(in.command_N(2), 0.0);

  // The fifth command after that one carries counter 5: docs/PROTOCOL.md's worked example,
  // boom 100 000 N, arm −50 000 N, bucket 1600 N, is 100#58A58661793E1900.
  for (int i = 0; i < 4; ++i) nodes.controller.send_command({0.0, 0.0, 0.0});
  nodes.controller.flush();
  static_cast<void>(nodes.recorded());
  nodes.controller.send_command({100000.0, -50000.0, 1600.0});
  nodes.controller.flush();
  const std::vector<can::CanFrame> frames = nodes.recorded();
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].id, 0x100);
  EXPECT_EQ(hex(frames[0]), "58A58661793E1900");
  nodes.plant.drain(in);
  ASSERT_TRUE(in.command_received);
  EXPECT_EQ(in.command_N(0), 100000.0);
  EXPECT_EQ(in.command_N(1), -50000.0);
  EXPECT_EQ(in.command_N(2), 1600.0);
  EXPECT_EQ(in.rejected_frames, 0U);

  // A burst of SYNCs in one call, in order.
  nodes.controller.send_syncs(1, 10);
  nodes.controller.flush();
  nodes.plant.drain(in);
  EXPECT_FALSE(in.command_received);
  EXPECT_EQ(in.syncs_received, 10);
  EXPECT_EQ(in.last_sync_tick, 10U);
  EXPECT_EQ(in.lost_frames, 0U);

  // The controller's status, kept between drains.
  nodes.controller.send_status({hal::io::ControllerState::safe_hold, FaultCode::sensor_timeout, 3, 2, 1});
  nodes.controller.flush();
  nodes.plant.drain(in);
  EXPECT_TRUE(in.controller_status_seen);
  EXPECT_EQ(in.controller_state, hal::io::ControllerState::safe_hold);
  EXPECT_EQ(in.controller_fault, FaultCode::sensor_timeout) << "and why";
  nodes.plant.drain(in);
  EXPECT_TRUE(in.controller_status_seen) << "the last status persists";
  EXPECT_EQ(in.controller_state, hal::io::ControllerState::safe_hold);
  EXPECT_EQ(in.controller_fault, FaultCode::sensor_timeout);
  EXPECT_EQ(nodes.controller.sends().sent, 1U + 5U + 10U + 1U);
  EXPECT_EQ(nodes.controller.sends().unencodable, 0U);

  // The plant's status reaches the controller, and persists too.
  nodes.plant.send_status({PlantState::locked, FaultCode::command_timeout, 0, 0, 0});
  nodes.plant.flush();
  SensorSnapshot s;
  nodes.controller.read_sensors(s);
  EXPECT_TRUE(s.plant_status_seen);
  EXPECT_EQ(s.plant_state, PlantState::locked);
  nodes.controller.read_sensors(s);
  EXPECT_EQ(s.plant_state, PlantState::locked);
}

TEST(ControllerLink, ACommandTheDbcCannotCarryIsNotSentAndIsCounted) {
  // ±1 MN are the DBC's limits for the set-points (docs/PROTOCOL.md, encode policy).
  LinkedNodes nodes;
  nodes.controller.send_command({1.2e6, 0.0, 0.0});
  nodes.controller.flush();
  EXPECT_TRUE(nodes.recorded().empty());
  EXPECT_EQ(nodes.controller.sends().unencodable, 1U);
  EXPECT_EQ(nodes.controller.sends().sent, 0U);
}

TEST(ControllerLink, ReportsBusOffWhileTheCanControllerIsOff) {
  LinkedNodes nodes;
  SensorSnapshot s;
  nodes.controller.read_sensors(s);
  EXPECT_FALSE(s.bus_off);
  can::CanErrorFrame bus_off;
  bus_off.classes = can::error_class::kBusOff;
  nodes.controller_end.inject_error_frame(bus_off);
  nodes.controller.read_sensors(s);
  EXPECT_TRUE(s.bus_off);
  EXPECT_EQ(nodes.controller.read_next_sensor_set(s, nodes.clock.peek_ns() - 1, nodes.clock.peek_ns(), 0),
            SensorSetStatus::timeout);
  EXPECT_TRUE(s.bus_off) << "in lockstep too";
}

TEST(ControllerLink, ASensorValueTheDbcCannotCarryIsNotSentAndTheSetStaysIncomplete) {
  // θ3 = 0 rad lies outside EncoderBoomArm's [−2.85, −0.25] rad: the plant does not send that
  // frame (encode policy) and counts it; the controller gets two frames of the set, not three.
  LinkedNodes nodes;
  nodes.plant.send_sensors(reading(0.2, 0.0, -1.2, 0.0, 0.0), 0);
  nodes.plant.flush();
  EXPECT_EQ(nodes.plant.sends().unencodable, 1U);
  EXPECT_EQ(nodes.plant.sends().sent, 2U);
  SensorSnapshot s;
  nodes.controller.read_sensors(s);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.rejected_frames, 0U);
}

TEST(ControllerLink, EveryBadFrameIsRejectedAndCountedUnderItsOwnReason) {
  LinkedNodes nodes;
  const RejectionCounters& rj = nodes.controller.rejections();
  SensorSnapshot s;
  hal::protocol::EncoderBoomArm boom;
  boom.theta2_rad = 0.25;
  boom.theta3_rad = -1.5;
  const can::CanFrame good0 = packed(boom, 0);

  // A bad CRC.
  can::CanFrame corrupted = good0;
  corrupted.data[0] ^= 0x01U;
  nodes.inject(corrupted);
  nodes.controller.read_sensors(s);
  EXPECT_EQ(rj.bad_crc, 1U);
  EXPECT_EQ(s.last_rejection, FaultCode::bad_crc);
  EXPECT_EQ(s.rejected_frames, 1U);
  EXPECT_FALSE(s.complete);

  // A stale counter: the same good frame twice; the first is accepted.
  nodes.inject(good0);
  nodes.inject(good0);
  nodes.controller.read_sensors(s);
  EXPECT_EQ(rj.bad_counter, 1U);
  EXPECT_EQ(s.last_rejection, FaultCode::bad_counter);
  EXPECT_EQ(s.rejected_frames, 2U);

  // A wrong length: five bytes where the DBC says six (reported with the CRC code).
  nodes.inject(protected_frame(0x181, 0x1181, {0x01, 0x02, 0x03, 0x04}));
  nodes.controller.read_sensors(s);
  EXPECT_EQ(rj.wrong_length, 1U);
  EXPECT_EQ(s.last_rejection, FaultCode::bad_crc);
  EXPECT_EQ(s.rejected_frames, 3U);

  // A value out of range: θ2 = 1.25 rad (raw 125 000; the DBC's limit is 1.2 rad) with a good
  // CRC and the next counter, 1.
  nodes.inject(encoder_boom_arm_by_hand(1, 125000, 136000));
  nodes.controller.read_sensors(s);
  EXPECT_EQ(rj.out_of_range, 1U);
  EXPECT_TRUE(s.value_out_of_range);
  EXPECT_EQ(s.last_rejection, FaultCode::value_out_of_range);
  EXPECT_EQ(s.rejected_frames, 4U);

  // Foreign identifiers inside the listened blocks: 0x1A0 (no such message) and 0x710 (the
  // controller's own status, from a second controller).
  nodes.inject(protected_frame(0x1A0, 0x11A0, {0x00, 0x00}));
  nodes.inject(protected_frame(0x710, 0x1710, {0, 0, 0, 0, 0, 0, 0}));
  nodes.controller.read_sensors(s);
  EXPECT_EQ(rj.foreign_id, 2U);
  EXPECT_FALSE(s.value_out_of_range) << "reported in the read that saw it only";
  EXPECT_EQ(s.rejected_frames, 6U);

  // Outside the blocks: another subsystem's traffic, filtered before the link sees it.
  nodes.inject(protected_frame(0x300, 0x1300, {0x00, 0x00}));
  nodes.controller.read_sensors(s);
  EXPECT_EQ(s.rejected_frames, 6U);

  EXPECT_EQ(rj.bad_crc, 1U);
  EXPECT_EQ(rj.bad_counter, 1U);
  EXPECT_EQ(rj.wrong_length, 1U);
  EXPECT_EQ(rj.out_of_range, 1U);
  EXPECT_EQ(rj.foreign_id, 2U);
  EXPECT_EQ(rj.total(), 6U);
  EXPECT_EQ(s.lost_frames, 0U);
  EXPECT_FALSE(s.ever_complete) << "no bucket or force frame ever came";
}

TEST(ControllerLink, LostFramesAreCountedFromCounterGaps) {
  LinkedNodes nodes;
  SensorSnapshot s;
  plant_sends(nodes, 0);
  plant_sends(nodes, 1);
  nodes.controller.read_sensors(s);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.reading.source_tick, 1);
  // Subintervals 2 and 3 lost on the way: each of the three messages' counters jumps by 3
  // (within max_delta_counter 3): 2 frames lost each, 6 in all, and the set is accepted.
  plant_sends(nodes, 4);
  nodes.controller.read_sensors(s);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.lost_frames, 6U);
  EXPECT_EQ(s.reading.source_tick, 4) << "the subinterval index counts the lost ones";
  EXPECT_NEAR(s.reading.theta_rad(0), 0.104, 1e-12);
  EXPECT_EQ(s.rejected_frames, 0U);

  // A jump of 5 (subintervals 5..8 lost) exceeds max_delta_counter: the frames of 9 are
  // rejected as out of sequence (not counted as lost: the gap is unknown); the frames of 10
  // continue them and resynchronise.
  plant_sends(nodes, 9);
  nodes.controller.read_sensors(s);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(nodes.controller.rejections().bad_counter, 3U);
  plant_sends(nodes, 10);
  nodes.controller.read_sensors(s);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.reading.source_tick, 10);
  EXPECT_EQ(s.lost_frames, 6U);
}

TEST(ControllerLink, ReadingsOfTwoSubintervalsAreNeverMixed) {
  LinkedNodes nodes;
  SensorSnapshot s;
  plant_sends(nodes, 3);
  nodes.controller.read_sensors(s);
  ASSERT_TRUE(s.complete);

  // Subinterval 4: the encoders arrive, its force frame is lost; then the force frame of 5.
  hal::protocol::EncoderBucket bucket;
  bucket.theta4_rad = -1.0;
  hal::protocol::EncoderBoomArm boom;
  boom.theta2_rad = 0.5;
  boom.theta3_rad = -1.0;
  hal::protocol::BucketForce force;
  force.force_tangential_N = 2000.0;
  force.force_normal_N = -100.0;
  nodes.inject(packed(bucket, 4));
  nodes.inject(packed(boom, 4));
  nodes.inject(packed(force, 5));
  nodes.controller.read_sensors(s);
  EXPECT_FALSE(s.complete) << "angles of 4 and the force of 5 are not a set";
  EXPECT_NEAR(s.reading.theta_rad(0), 0.103, 1e-12) << "the values stay those of set 3";
  EXPECT_EQ(s.reading.source_tick, 3);

  // The encoders of 5 complete set 5 with its own force.
  hal::protocol::EncoderBucket bucket5;
  bucket5.theta4_rad = -0.9;
  hal::protocol::EncoderBoomArm boom5;
  boom5.theta2_rad = 0.6;
  boom5.theta3_rad = -0.9;
  nodes.inject(packed(bucket5, 5));
  nodes.inject(packed(boom5, 5));
  nodes.controller.read_sensors(s);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.reading.source_tick, 5);
  EXPECT_NEAR(s.reading.theta_rad(0), 0.6, 1e-12);
  EXPECT_NEAR(s.reading.theta_rad(1), -0.9, 1e-12);
  EXPECT_NEAR(s.reading.theta_rad(2), -0.9, 1e-12);
  EXPECT_NEAR(s.reading.bucket_force.tangential_N, 2000.0, 1e-9);
  EXPECT_EQ(s.rejected_frames, 0U);
}

TEST(ControllerLink, ReadNextSensorSetTakesTheWantedSetAndLeavesLaterOnesQueued) {
  LinkedNodes nodes;
  for (std::uint64_t k = 0; k < 3; ++k) nodes.plant.send_sensors(reading_of(k), k);
  nodes.plant.flush();  // a pipelined plant's answer to a burst of SYNCs
  const std::int64_t deadline = nodes.clock.peek_ns() + 5 * kMs;
  for (std::uint64_t k = 0; k < 3; ++k) {
    SensorSnapshot s;
    ASSERT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), k), SensorSetStatus::complete)
        << "set " << k;
    EXPECT_TRUE(s.complete);
    EXPECT_EQ(s.reading.source_tick, static_cast<std::int64_t>(k));
    EXPECT_NEAR(s.reading.theta_rad(0), 0.1 + 0.001 * static_cast<double>(k), 1e-12);
  }
  EXPECT_EQ(nodes.clock.reads(), 0U) << "a set already queued needs no look at the clock";
}

TEST(ControllerLink, ReadNextSensorSetReportsASetWithARejectedFrameAsSkipped) {
  LinkedNodes nodes;
  SensorSnapshot s;
  const std::int64_t deadline = nodes.clock.peek_ns() + 5 * kMs;
  plant_sends(nodes, 0);
  plant_sends(nodes, 1);
  ASSERT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 0), SensorSetStatus::complete);
  ASSERT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 1), SensorSetStatus::complete);
  // Set 2's first frame (the bucket encoder) is corrupted on the wire; set 3 follows.
  nodes.plant_bus.corrupt_next_sent(0, 0x01U);
  plant_sends(nodes, 2);
  plant_sends(nodes, 3);
  EXPECT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 2), SensorSetStatus::skipped);
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.last_rejection, FaultCode::bad_crc);
  EXPECT_EQ(s.reading.source_tick, 1) << "the values stay those of set 1";
  // The frame of 3 that showed set 2 incomplete stays staged: set 3 completes.
  EXPECT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 3), SensorSetStatus::complete);
  EXPECT_EQ(s.reading.source_tick, 3);
  EXPECT_NEAR(s.reading.theta_rad(0), 0.103, 1e-12);
  EXPECT_EQ(nodes.controller.rejections().bad_crc, 1U);
}

TEST(ControllerLink, ReadNextSensorSetIsNotMisledByAStaleReplay) {
  LinkedNodes nodes;
  SensorSnapshot s;
  const std::int64_t deadline = nodes.clock.peek_ns() + 5 * kMs;
  plant_sends(nodes, 0);
  plant_sends(nodes, 1);
  ASSERT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 0), SensorSetStatus::complete);
  std::vector<can::CanFrame> wire = nodes.recorded();
  const can::CanFrame* boom_of_1 = nullptr;
  for (const can::CanFrame& f : wire) {
    if (f.id == 0x181 && (f.data[1] & 0x0FU) == 1U) boom_of_1 = &f;
  }
  ASSERT_NE(boom_of_1, nullptr);
  ASSERT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 1), SensorSetStatus::complete);
  // While set 2 is awaited, a replay of set 1's boom frame arrives first: rejected (stale
  // counter), and no sign that set 2 is incomplete.
  nodes.inject(*boom_of_1);
  plant_sends(nodes, 2);
  EXPECT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 2), SensorSetStatus::complete);
  EXPECT_EQ(s.reading.source_tick, 2);
  EXPECT_EQ(nodes.controller.rejections().bad_counter, 1U);
}

TEST(ControllerLink, ReadNextSensorSetEndsAtItsDeadline) {
  LinkedNodes nodes;
  SensorSnapshot s;
  // A deadline already passed: one look at the queue, then timeout.
  EXPECT_EQ(nodes.controller.read_next_sensor_set(s, nodes.clock.peek_ns() - 1, nodes.clock.peek_ns(), 0),
            SensorSetStatus::timeout);
  EXPECT_FALSE(s.complete);

  // Two of set 0's three frames arrive, then nothing. The link waits on the bus until the loop
  // clock has passed the deadline (the fake clock moves 1 ms per read, kLinkClockStepPerRead_ns).
  hal::protocol::EncoderBucket bucket;
  bucket.theta4_rad = -1.0;
  hal::protocol::BucketForce force;
  nodes.inject(packed(bucket, 0));
  nodes.inject(packed(force, 0));
  const std::int64_t deadline = nodes.clock.peek_ns() + 3 * kMs;
  EXPECT_EQ(nodes.controller.read_next_sensor_set(s, deadline, nodes.clock.peek_ns(), 0), SensorSetStatus::timeout);
  EXPECT_FALSE(s.complete);
  EXPECT_FALSE(s.ever_complete);
  EXPECT_GE(nodes.clock.peek_ns(), deadline);
  EXPECT_EQ(s.rejected_frames, 0U) << "an incomplete set is missing data, not a rejection";

  // A complete set of another subinterval does not end the wait for the wanted one.
  plant_sends(nodes, 1);
  const std::int64_t later = nodes.clock.peek_ns() + 3 * kMs;
  EXPECT_EQ(nodes.controller.read_next_sensor_set(s, later, nodes.clock.peek_ns(), 7), SensorSetStatus::timeout);
  EXPECT_FALSE(s.complete) << "set 1 is not the wanted set 7";
  EXPECT_GE(nodes.clock.peek_ns(), later);
}

}  // namespace
}  // namespace hal::link::testing

namespace hal::link::testing {
namespace {

/// A CanBus that only counts: how many bus calls, and which frames in each.
class CallCountingBus final : public can::CanBus {
 public:
  can::SendStatus send(const can::CanFrame& frame) noexcept override {
    calls.push_back({frame.id});
    return can::SendStatus::ok;
  }
  std::size_t send_many(std::span<const can::CanFrame> frames) noexcept override {
    std::vector<std::uint32_t> ids;
    for (const can::CanFrame& f : frames) ids.push_back(f.id);
    calls.push_back(ids);
    return frames.size();
  }
  can::ReceiveStatus receive(can::CanFrame& /*frame*/) noexcept override { return can::ReceiveStatus::empty; }
  can::BusHealth health() const noexcept override { return {}; }

  std::vector<std::vector<std::uint32_t>> calls;
};

TEST(ControllerLink, ASamplesCommandStatusAndSyncBurstGoOutInOneBusCallInOrder) {
  CallCountingBus bus;
  excavator::test_support::FakeLoopClock clock(kLinkClockStart_ns);
  ControllerLink link(bus, clock);
  link.send_command({0.0, 0.0, 0.0});
  link.send_status({hal::io::ControllerState::dig, FaultCode::none, 0, 0, 0});
  link.send_syncs(11, 20);
  EXPECT_TRUE(bus.calls.empty()) << "queued, not sent";
  hal::io::SensorSnapshot s;
  // The lockstep wait flushes first: what it waits for needs the SYNCs on the bus.
  EXPECT_EQ(link.read_next_sensor_set(s, clock.peek_ns(), clock.peek_ns(), 11), hal::io::SensorSetStatus::timeout);
  ASSERT_EQ(bus.calls.size(), 1U) << "one bus call (one sendmmsg on SocketCAN)";
  std::vector<std::uint32_t> expected = {0x100, 0x710};
  for (int k = 0; k < 10; ++k) expected.push_back(0x080);
  EXPECT_EQ(bus.calls[0], expected) << "command, status, then the SYNCs in tick order";
  link.flush();
  EXPECT_EQ(bus.calls.size(), 1U) << "an empty queue makes no bus call";
  EXPECT_EQ(link.sends().sent, 12U);
}

TEST(ControllerLink, AFullSendQueueGoesOutEarlyAndNothingIsDropped) {
  CallCountingBus bus;
  excavator::test_support::FakeLoopClock clock(kLinkClockStart_ns);
  ControllerLink link(bus, clock);
  link.send_syncs(1, 60);  // more than the queue holds (FrameSendQueue::kCapacity, 48)
  link.flush();
  ASSERT_EQ(bus.calls.size(), 2U);
  EXPECT_EQ(bus.calls[0].size(), FrameSendQueue::kCapacity);
  EXPECT_EQ(bus.calls[0].size() + bus.calls[1].size(), 60U);
  EXPECT_EQ(link.sends().sent, 60U);
}

}  // namespace
}  // namespace hal::link::testing
