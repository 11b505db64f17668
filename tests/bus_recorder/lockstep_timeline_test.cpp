// The machine-time stamping of lockstep logs (tools/bus_recorder/lockstep_timeline.hpp),
// on hand-built arrival sequences whose stamps are worked out in the comments: a lockstep
// dig's start, one sample period with its SYNCs sent ahead, alive counters that wrap, frames
// that must not move the timeline, and the end of the dig.
#include "tools/bus_recorder/lockstep_timeline.hpp"

#include <cstdint>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "hal/protocol/excavator_messages.hpp"

namespace excavator::tools {
namespace {

using hal::can::LoggedFrame;
namespace protocol = hal::protocol;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kUs = 1'000;
constexpr std::int64_t kSubinterval = 1 * kMs;
constexpr std::int64_t kIdleAfter = 1000 * kMs;

template <typename Message>
LoggedFrame frame_of(const Message& msg, std::uint8_t counter, std::int64_t kernel_ns) {
  const protocol::PackedFrame packed = protocol::pack(msg, counter);
  LoggedFrame f;
  f.id = packed.id;
  f.length = packed.dlc;
  const auto payload = packed.payload();
  std::copy(payload.begin(), payload.end(), f.data.begin());
  f.timestamp_ns = kernel_ns;
  return f;
}

LoggedFrame sync(std::uint32_t tick, std::int64_t kernel_ns) {
  protocol::Sync msg;
  msg.tick = tick;
  return frame_of(msg, static_cast<std::uint8_t>(tick), kernel_ns);
}

/// The three sensor frames of subinterval `k`, in the plant's order (bucket, force, boom/arm).
std::vector<LoggedFrame> sensor_set(std::uint64_t k, std::int64_t kernel_ns) {
  const auto counter = static_cast<std::uint8_t>(k % 16);
  return {frame_of(protocol::EncoderBucket{}, counter, kernel_ns),
          frame_of(protocol::BucketForce{}, counter, kernel_ns + kUs),
          frame_of(protocol::EncoderBoomArm{}, counter, kernel_ns + 2 * kUs)};
}

LoggedFrame command(std::uint8_t counter, std::int64_t kernel_ns) {
  return frame_of(protocol::CylinderCommand{}, counter, kernel_ns);
}

/// "id@stamp_us" per frame, stamps relative to `origin_ns`.
std::vector<std::string> described(const std::vector<LoggedFrame>& frames, std::int64_t origin_ns) {
  std::vector<std::string> out;
  for (const LoggedFrame& f : frames) {
    char id[8];
    std::snprintf(id, sizeof id, "%03X", static_cast<unsigned>(f.id));
    out.push_back(std::string(id) + "@" + std::to_string((f.timestamp_ns - origin_ns) / kUs));
  }
  return out;
}

TEST(LockstepTimeline, PlacesEachFrameInItsSubintervalAtTheMachinesTime) {
  LockstepTimeline timeline(kSubinterval, kIdleAfter);
  const std::int64_t t = 100'000 * kMs;  // kernel times: 100 s, then the host's pace
  std::vector<LoggedFrame> arrivals;
  arrivals.push_back(command(0, t - 50 * kMs));  // before any SYNC: keeps its kernel time
  arrivals.push_back(sync(0, t + 345));          // 345 ns: t0 is cut to the µs, t
  for (const LoggedFrame& f : sensor_set(0, t + 3 * kMs)) arrivals.push_back(f);
  arrivals.push_back(command(1, t + 4 * kMs));  // the command of sample 0
  for (std::uint32_t k = 1; k <= 10; ++k) arrivals.push_back(sync(k, t + 4 * kMs + k * kUs));
  for (std::uint64_t k = 1; k <= 10; ++k) {
    for (const LoggedFrame& f : sensor_set(k, t + 5 * kMs + static_cast<std::int64_t>(k) * 10 * kUs)) {
      arrivals.push_back(f);
    }
  }
  arrivals.push_back(command(2, t + 6 * kMs));  // the command of sample 1, after set 10
  for (const LoggedFrame& f : arrivals) timeline.add(f);
  std::vector<LoggedFrame> out;
  timeline.take_ready(out, true);
  ASSERT_EQ(out.size(), arrivals.size()) << "nothing dropped, nothing added";

  std::vector<std::string> expected = {"100@-50000", "080@0", "182@1", "183@2", "181@3", "100@4"};
  for (int k = 1; k <= 10; ++k) {
    const int ms = k * 1000;  // SYNC(k) at t0 + k ms, then its set, 1 µs apart
    expected.push_back("080@" + std::to_string(ms));
    expected.push_back("182@" + std::to_string(ms + 1));
    expected.push_back("183@" + std::to_string(ms + 2));
    expected.push_back("181@" + std::to_string(ms + 3));
  }
  expected.push_back("100@10004");  // answers set 10: after it, in subinterval 10
  EXPECT_EQ(described(out, t), expected);
}

TEST(LockstepTimeline, CountsSubintervalsOnAcrossTheAliveCounterWrapAndOverLostSets) {
  LockstepTimeline timeline(kSubinterval, kIdleAfter);
  const std::int64_t t = 5'000 * kMs;
  for (std::uint64_t k = 0; k <= 17; ++k) {
    const std::int64_t at = t + static_cast<std::int64_t>(k) * 7 * kUs;
    timeline.add(sync(static_cast<std::uint32_t>(k), at));
    if (k == 13 || k == 14) continue;  // two sets lost on the way: the counters jump from 12 to 15
    for (const LoggedFrame& f : sensor_set(k, at + kUs)) timeline.add(f);
  }
  std::vector<LoggedFrame> out;
  timeline.take_ready(out, true);
  ASSERT_EQ(out.size(), 18U + 16U * 3U);
  const std::vector<std::string> d = described(out, t);
  // The boom/arm frame comes last in each set: SYNC(k) at k ms, the set 1–3 µs after it.
  std::vector<std::string> boom_arm;
  for (const std::string& s : d) {
    if (s.rfind("181@", 0) == 0) boom_arm.push_back(s);
  }
  ASSERT_EQ(boom_arm.size(), 16U);
  EXPECT_EQ(boom_arm[12], "181@12003");
  EXPECT_EQ(boom_arm[13], "181@15003") << "counter 15 after 12: subinterval 15";
  EXPECT_EQ(boom_arm[14], "181@16003") << "counter 0 after 15: subinterval 16, not 0";
  EXPECT_EQ(boom_arm[15], "181@17003");
}

TEST(LockstepTimeline, FramesWithABadCrcOrAnotherKindDoNotMoveTheTimeline) {
  LockstepTimeline timeline(kSubinterval, kIdleAfter);
  const std::int64_t t = 7'000 * kMs;
  timeline.add(sync(0, t));
  LoggedFrame forged = sync(900, t + 1 * kUs);
  forged.data[0] ^= 0xFFU;  // CRC broken: an injected frame, not the controller's tick
  timeline.add(forged);
  LoggedFrame remote;
  remote.type = hal::can::LoggedFrameType::remote;
  remote.id = 0x080;
  remote.timestamp_ns = t + 2 * kUs;
  timeline.add(remote);
  for (const LoggedFrame& f : sensor_set(0, t + 3 * kUs)) timeline.add(f);
  std::vector<LoggedFrame> out;
  timeline.take_ready(out, true);
  ASSERT_EQ(out.size(), 6U);
  EXPECT_EQ(described(out, t), (std::vector<std::string>{"080@0", "080@1", "080@2", "182@3", "183@4", "181@5"}))
      << "both stay in subinterval 0, in order of arrival";
}

TEST(LockstepTimeline, AfterTheSyncsStopTimeRunsOnAsTheKernels) {
  LockstepTimeline timeline(kSubinterval, kIdleAfter);
  const std::int64_t t = 9'000 * kMs;
  timeline.add(sync(0, t));
  for (const LoggedFrame& f : sensor_set(0, t + 10 * kUs)) timeline.add(f);
  timeline.add(sync(1, t + 20 * kUs));
  for (const LoggedFrame& f : sensor_set(1, t + 30 * kUs)) timeline.add(f);
  // A status heartbeat 2.5 s (kernel) after the last SYNC, then another 0.1 s later.
  timeline.add(command(5, t + 20 * kUs + 2500 * kMs));
  timeline.add(command(6, t + 20 * kUs + 2600 * kMs));
  std::vector<LoggedFrame> out;
  timeline.take_ready(out, true);
  ASSERT_EQ(out.size(), 10U);
  // Machine time reached: subinterval 1 at t0 + 1 ms; the heartbeats 2.5 s and 2.6 s after it.
  EXPECT_EQ(out[8].timestamp_ns - t, 1 * kMs + 2500 * kMs);
  EXPECT_EQ(out[9].timestamp_ns - t, 1 * kMs + 2600 * kMs);
}

TEST(LockstepTimeline, HoldsBackOnlyWhatALaterFrameCanStillPrecede) {
  LockstepTimeline timeline(kSubinterval, kIdleAfter);
  const std::int64_t t = 11'000 * kMs;
  timeline.add(sync(0, t));
  for (const LoggedFrame& f : sensor_set(0, t + kUs)) timeline.add(f);
  for (std::uint32_t k = 1; k <= 10; ++k) timeline.add(sync(k, t + 10 * kUs));
  std::vector<LoggedFrame> out;
  timeline.take_ready(out, false);
  EXPECT_TRUE(out.empty()) << "subinterval 0 can still get frames that answer set 0";
  for (const LoggedFrame& f : sensor_set(1, t + 20 * kUs)) timeline.add(f);
  timeline.take_ready(out, false);
  EXPECT_EQ(out.size(), 4U) << "SYNC(0) and set 0 are final once set 1 is in";
  EXPECT_EQ(timeline.held(), 13U) << "SYNC(1..10) and set 1";
}

}  // namespace
}  // namespace excavator::tools
