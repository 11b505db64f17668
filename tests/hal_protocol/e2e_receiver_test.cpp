// E2eReceiver: the decision table of e2e_receiver.hpp, row by row, with every outcome counted.
#include "hal/protocol/e2e_receiver.hpp"

#include <array>
#include <cstdint>
#include <gtest/gtest.h>
#include <span>
#include <vector>

#include "hal/protocol/e2e_frame.hpp"

namespace {

using hal::protocol::E2eCounters;
using hal::protocol::E2eReceiver;
using hal::protocol::E2eReceiverConfig;
using hal::protocol::E2eStatus;

constexpr std::uint16_t kDataId = 0x1181U;
constexpr std::size_t kDlc = 6;

/// A protected 6-byte frame with alive counter `counter` and filler `fill`.
std::array<std::uint8_t, kDlc> frame(std::uint8_t counter, std::uint8_t fill = 0x5AU) {
  std::array<std::uint8_t, kDlc> bytes{};
  bytes[1] = static_cast<std::uint8_t>((fill & 0xF0U) | (counter & 0x0FU));
  for (std::size_t i = 2; i < kDlc; ++i) {
    bytes[i] = static_cast<std::uint8_t>(fill + i);
  }
  bytes[0] = hal::protocol::e2e_crc(kDataId, bytes);
  return bytes;
}

E2eReceiver receiver(std::uint8_t max_delta_counter = 1, std::uint64_t timeout_ticks = 3) {
  return E2eReceiver(E2eReceiverConfig{kDataId, kDlc, max_delta_counter, timeout_ticks});
}

/// Counters as one comparable list: ok, ok_some_lost, initial, repeated, wrong_sequence,
/// bad_crc, wrong_length, lost_frames.
std::vector<std::uint32_t> all(const E2eCounters& c) {
  return {c.ok, c.ok_some_lost, c.initial, c.repeated, c.wrong_sequence, c.bad_crc, c.wrong_length, c.lost_frames};
}

TEST(E2eReceiver, FirstGoodFrameIsInitialAndTheNextInSequenceOk) {
  E2eReceiver rx = receiver();
  EXPECT_TRUE(rx.timed_out(0)) << "nothing received yet";
  EXPECT_EQ(rx.check(frame(9), 0), E2eStatus::initial);
  EXPECT_EQ(rx.check(frame(10), 1), E2eStatus::ok);
  EXPECT_EQ(rx.check(frame(11), 2), E2eStatus::ok);
  EXPECT_EQ(all(rx.counters()), (std::vector<std::uint32_t>{2, 0, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(rx.counters().accepted(), 3U);
  EXPECT_EQ(rx.counters().rejected(), 0U);
  EXPECT_EQ(rx.last_counter(), 11U);
}

TEST(E2eReceiver, CounterWrapsFrom15To0) {
  E2eReceiver rx = receiver();
  EXPECT_EQ(rx.check(frame(14), 0), E2eStatus::initial);
  EXPECT_EQ(rx.check(frame(15), 1), E2eStatus::ok);
  EXPECT_EQ(rx.check(frame(0), 2), E2eStatus::ok);
  EXPECT_EQ(rx.check(frame(1), 3), E2eStatus::ok);
}

TEST(E2eReceiver, RepeatedCounterIsStaleAndRejected) {
  E2eReceiver rx = receiver();
  ASSERT_EQ(rx.check(frame(4), 0), E2eStatus::initial);
  EXPECT_EQ(rx.check(frame(4), 1), E2eStatus::repeated);
  EXPECT_EQ(rx.check(frame(4, 0x11U), 1), E2eStatus::repeated) << "new data, same counter";
  EXPECT_EQ(rx.check(frame(5), 2), E2eStatus::ok);
  EXPECT_EQ(all(rx.counters()), (std::vector<std::uint32_t>{1, 0, 1, 2, 0, 0, 0, 0}));
}

TEST(E2eReceiver, AGapWithinMaxDeltaCounterIsAcceptedAndCountedLost) {
  E2eReceiver rx = receiver(/*max_delta_counter=*/3);
  ASSERT_EQ(rx.check(frame(0), 0), E2eStatus::initial);
  EXPECT_EQ(rx.check(frame(2), 1), E2eStatus::ok_some_lost);    // 1 lost
  EXPECT_EQ(rx.check(frame(5), 2), E2eStatus::ok_some_lost);    // 2 lost
  EXPECT_EQ(rx.check(frame(9), 3), E2eStatus::wrong_sequence);  // jump of 4 > 3
  EXPECT_EQ(rx.check(frame(10), 4), E2eStatus::initial) << "a second frame continuing the jump resyncs";
  EXPECT_EQ(rx.check(frame(11), 5), E2eStatus::ok) << "and the sequence goes on from there";
  EXPECT_EQ(all(rx.counters()), (std::vector<std::uint32_t>{1, 2, 2, 0, 1, 0, 0, 3}));
}

TEST(E2eReceiver, AnyGapIsAWrongSequenceWhenNoLossIsTolerated) {
  E2eReceiver rx = receiver(/*max_delta_counter=*/1);
  ASSERT_EQ(rx.check(frame(7), 0), E2eStatus::initial);
  EXPECT_EQ(rx.check(frame(9), 1), E2eStatus::wrong_sequence);
  EXPECT_EQ(rx.check(frame(6), 2), E2eStatus::wrong_sequence) << "backwards = jump of 13";
  EXPECT_EQ(rx.counters().wrong_sequence, 2U);
  EXPECT_EQ(rx.counters().lost_frames, 0U) << "a rejected jump says nothing reliable about losses";
  EXPECT_EQ(rx.check(frame(8), 3), E2eStatus::ok) << "the genuine sequence was never left";
}

TEST(E2eReceiver, AStaleReplayCostsNoGenuineFrame) {
  E2eReceiver rx = receiver(/*max_delta_counter=*/3);
  ASSERT_EQ(rx.check(frame(3), 0), E2eStatus::initial);
  EXPECT_EQ(rx.check(frame(4), 1), E2eStatus::ok);
  EXPECT_EQ(rx.check(frame(12), 1), E2eStatus::wrong_sequence) << "an old frame replayed";
  EXPECT_EQ(rx.check(frame(5), 2), E2eStatus::ok) << "the genuine next frame is still in sequence";
  EXPECT_EQ(rx.check(frame(4), 2), E2eStatus::wrong_sequence) << "a replay of the previous one";
  EXPECT_EQ(rx.check(frame(6), 3), E2eStatus::ok);
  EXPECT_EQ(rx.counters().wrong_sequence, 2U);
}

TEST(E2eReceiver, BadCrcIsRejectedWithoutTouchingTheSequence) {
  E2eReceiver rx = receiver();
  ASSERT_EQ(rx.check(frame(1), 0), E2eStatus::initial);
  auto corrupted = frame(2);
  corrupted[3] = static_cast<std::uint8_t>(corrupted[3] ^ 0x10U);
  EXPECT_EQ(rx.check(corrupted, 1), E2eStatus::bad_crc);
  auto bad_crc_byte = frame(2);
  bad_crc_byte[0] = static_cast<std::uint8_t>(bad_crc_byte[0] + 1U);
  EXPECT_EQ(rx.check(bad_crc_byte, 1), E2eStatus::bad_crc);
  EXPECT_EQ(rx.check(frame(2), 1), E2eStatus::ok) << "counter 2 is still the expected next one";
  EXPECT_EQ(all(rx.counters()), (std::vector<std::uint32_t>{1, 0, 1, 0, 0, 2, 0, 0}));
}

TEST(E2eReceiver, FrameOfAnotherDataIdFailsTheCrc) {
  E2eReceiver rx = receiver();
  std::array<std::uint8_t, kDlc> foreign = frame(0);
  foreign[0] = hal::protocol::e2e_crc(0x1182U, foreign);  // EncoderBucket's data ID
  EXPECT_EQ(rx.check(foreign, 0), E2eStatus::bad_crc);
  EXPECT_TRUE(rx.timed_out(0));
}

TEST(E2eReceiver, WrongLengthIsRejectedBeforeAnythingElse) {
  E2eReceiver rx = receiver();
  const auto good = frame(0);
  std::array<std::uint8_t, 8> longer{};
  std::copy(good.begin(), good.end(), longer.begin());
  EXPECT_EQ(rx.check(std::span<const std::uint8_t>(good).first(kDlc - 1U), 0), E2eStatus::wrong_length);
  EXPECT_EQ(rx.check(std::span<const std::uint8_t>(longer).first(kDlc + 1U), 0), E2eStatus::wrong_length);
  EXPECT_EQ(rx.check({}, 0), E2eStatus::wrong_length);
  EXPECT_EQ(all(rx.counters()), (std::vector<std::uint32_t>{0, 0, 0, 0, 0, 0, 3, 0}));
  EXPECT_EQ(rx.counters().rejected(), 3U);
}

TEST(E2eReceiver, TimesOutMoreThanTimeoutTicksAfterTheLastAcceptedFrameAndResyncs) {
  E2eReceiver rx = receiver(1, /*timeout_ticks=*/3);
  ASSERT_EQ(rx.check(frame(0), 100), E2eStatus::initial);
  EXPECT_FALSE(rx.timed_out(100));
  EXPECT_FALSE(rx.timed_out(103)) << "3 ticks of silence are allowed";
  EXPECT_TRUE(rx.timed_out(104));
  // After a timeout any counter is a fresh start, not a wrong sequence.
  EXPECT_EQ(rx.check(frame(9), 104), E2eStatus::initial);
  EXPECT_FALSE(rx.timed_out(104));
  EXPECT_EQ(rx.counters().initial, 2U);
  EXPECT_EQ(rx.counters().wrong_sequence, 0U);
}

TEST(E2eReceiver, RejectedFramesDoNotKeepASenderAlive) {
  // A sender stuck on one frame, sending garbage, or only ever jumping its counter must time
  // out like a silent one.
  E2eReceiver stuck = receiver(1, /*timeout_ticks=*/3);
  E2eReceiver jumping = receiver(1, /*timeout_ticks=*/3);
  ASSERT_EQ(stuck.check(frame(5), 0), E2eStatus::initial);
  ASSERT_EQ(jumping.check(frame(5), 0), E2eStatus::initial);
  auto corrupted = frame(6);
  corrupted[2] = static_cast<std::uint8_t>(corrupted[2] ^ 1U);
  for (std::uint64_t tick = 1; tick <= 10; ++tick) {
    EXPECT_EQ(stuck.check(frame(5), tick), E2eStatus::repeated);
    EXPECT_EQ(stuck.check(corrupted, tick), E2eStatus::bad_crc);
    EXPECT_EQ(stuck.timed_out(tick), tick > 3U) << "tick " << tick;
  }
  for (std::uint64_t tick = 1; tick <= 3; ++tick) {
    EXPECT_EQ(jumping.check(frame(static_cast<std::uint8_t>(5U + 2U * tick)), tick), E2eStatus::wrong_sequence);
  }
  EXPECT_TRUE(jumping.timed_out(4));
  EXPECT_EQ(jumping.check(frame(0), 4), E2eStatus::initial) << "once timed out, the next good frame resynchronises";
  EXPECT_EQ(stuck.counters().repeated, 10U);
  EXPECT_EQ(stuck.counters().bad_crc, 10U);
  EXPECT_EQ(jumping.counters().wrong_sequence, 3U);
}

TEST(E2eReceiver, WithoutTimeoutNeverTimesOutOnceSynchronised) {
  E2eReceiver rx = receiver(1, /*timeout_ticks=*/0);
  EXPECT_TRUE(rx.timed_out(0));
  ASSERT_EQ(rx.check(frame(0), 0), E2eStatus::initial);
  EXPECT_FALSE(rx.timed_out(1'000'000'000U));
  EXPECT_EQ(rx.check(frame(1), 1'000'000'000U), E2eStatus::ok);
}

TEST(E2eReceiver, ResetMakesTheNextGoodFrameInitialAndKeepsTheCounters) {
  E2eReceiver rx = receiver();
  ASSERT_EQ(rx.check(frame(0), 0), E2eStatus::initial);
  ASSERT_EQ(rx.check(frame(1), 1), E2eStatus::ok);
  rx.reset();
  EXPECT_FALSE(rx.synchronised());
  EXPECT_EQ(rx.check(frame(1), 2), E2eStatus::initial) << "reset forgets the last counter too";
  EXPECT_EQ(all(rx.counters()), (std::vector<std::uint32_t>{1, 0, 2, 0, 0, 0, 0, 0}));
}

TEST(E2eReceiver, OutOfRangeConfigurationIsClamped) {
  const E2eReceiver small(E2eReceiverConfig{kDataId, 1U, 0U, 0U});
  EXPECT_EQ(small.config().dlc, 2U);
  EXPECT_EQ(small.config().max_delta_counter, 1U);
  const E2eReceiver large(E2eReceiverConfig{kDataId, 64U, 200U, 0U});
  EXPECT_EQ(large.config().dlc, 8U);
  EXPECT_EQ(large.config().max_delta_counter, 15U);
  EXPECT_FALSE(hal::protocol::is_valid(E2eReceiverConfig{kDataId, 1U, 1U, 0U}));
  EXPECT_TRUE(hal::protocol::is_valid(E2eReceiverConfig{kDataId, 8U, 15U, 0U}));
}

TEST(E2eReceiver, StatusNamesAreStable) {
  // Summaries and logs print these; the HIL tests grep for them.
  EXPECT_EQ(to_string(E2eStatus::ok), "ok");
  EXPECT_EQ(to_string(E2eStatus::ok_some_lost), "ok_some_lost");
  EXPECT_EQ(to_string(E2eStatus::initial), "initial");
  EXPECT_EQ(to_string(E2eStatus::repeated), "repeated");
  EXPECT_EQ(to_string(E2eStatus::wrong_sequence), "wrong_sequence");
  EXPECT_EQ(to_string(E2eStatus::bad_crc), "bad_crc");
  EXPECT_EQ(to_string(E2eStatus::wrong_length), "wrong_length");
  EXPECT_TRUE(hal::protocol::is_accepted(E2eStatus::ok_some_lost));
  EXPECT_FALSE(hal::protocol::is_accepted(E2eStatus::repeated));
}

}  // namespace
