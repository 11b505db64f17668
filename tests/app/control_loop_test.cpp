// run_control_loop on the fake clock, in both modes (docs/RUNTIME.md, "The controller's
// loop"). Real time: absolute deadlines, late ticks run at once and counted, caught-up ticks
// back to back with a yield in between and never skipped, sample deadline misses. Lockstep:
// SYNC(k) before the wait for set k, a reply timeout counted as missing sensors, the command
// of a sample before the next SYNC. Every time and count is worked out by hand from
// config/default.toml in the test.
#include "firmware/app/control_loop.hpp"

#include <cstdint>
#include <gtest/gtest.h>
#include <memory>
#include <vector>

#include "tests/support/controller_rig.hpp"
#include "tests/support/fake_loop_clock.hpp"
#include "tests/support/port_printing.hpp"
#include "tests/support/port_trace.hpp"
#include "tests/support/scripted_controller_io.hpp"

namespace excavator::app {
namespace {

using test_support::ControllerRig;
using test_support::FakeLoopClock;
using test_support::PortCall;
using test_support::PortTrace;
using test_support::ScriptedControllerIo;
using test_support::SensorTraffic;
using test_support::SetAnswer;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kUs = 1'000;
constexpr std::int64_t kT0 = 7'000 * kMs;  // the loop clock when the loop starts

// config/default.toml, by hand (SetUp checks that the file still says so):
constexpr std::int64_t kSubinterval_ns = 1 * kMs;     // [timing] subinterval_s = 0.001
constexpr int kPerSample = 10;                        // sample_period_s 0.01 / 0.001
constexpr std::int64_t kReplyTimeout_ns = 200 * kMs;  // [runtime] lockstep_reply_timeout_s = 0.20
// A whole dig with the plant there from tick 0: hold 10 samples, plan 200, end hold 10; the
// app hands over at tick (10 + 200 − 1 + 10)·10 = 2190 (finished) and ends at tick 2191, which
// reads the fake plant's locked answer, so the loop runs ticks 0..2191.
constexpr std::uint64_t kDigTicks = 2192;

LoopSettings settings(LoopMode mode, std::uint64_t max_ticks) {
  LoopSettings s;
  s.mode = mode;
  s.subinterval_ns = kSubinterval_ns;
  s.subintervals_per_sample = kPerSample;
  s.lockstep_reply_timeout_ns = kReplyTimeout_ns;
  s.max_ticks = max_ticks;
  return s;
}

class ControlLoopTest : public ::testing::Test {
 protected:
  ControlLoopTest()
      : rig_(std::make_unique<ControllerRig>(test_support::stand_still_plant_configuration())),
        clock_(kT0, &trace_),
        io_(clock_, trace_, rig_->start_reading()) {}

  void SetUp() override {
    const config::DigConfiguration& c = rig_->config();
    ASSERT_EQ(c.timing.subinterval_s, 0.001);
    ASSERT_EQ(c.timing.subintervals_per_sample(), 10);
    ASSERT_EQ(c.runtime.lockstep_reply_timeout_s, 0.20);
    ASSERT_EQ(c.runtime.sensor_timeout_subintervals, 3);
    ASSERT_EQ(c.runtime.status_period_s, 0.10);
    ASSERT_EQ(c.runtime.plant_wait_timeout_s, 10.0);
    ASSERT_EQ(rig_->plan().samples(), 200U);
  }

  std::uint64_t run(LoopMode mode, std::uint64_t max_ticks, const volatile std::sig_atomic_t* stop = nullptr) {
    rig_->app().start();
    return run_control_loop(settings(mode, max_ticks), clock_, io_, rig_->app(), stats_, stop);
  }

  std::vector<std::uint64_t> command_ticks() const {
    std::vector<std::uint64_t> ticks;
    for (const test_support::CommandRecord& c : io_.commands()) ticks.push_back(c.reads_before - 1);
    return ticks;
  }

  std::unique_ptr<ControllerRig> rig_;
  PortTrace trace_;
  FakeLoopClock clock_;
  ScriptedControllerIo io_;
  LoopStatistics stats_;
};

// --- real time -----------------------------------------------------------------------------------

TEST_F(ControlLoopTest, RealTimeTicksFollowAbsoluteDeadlinesWithoutDrift) {
  // The plant never appears, so the schedule is never moved: tick k is due at
  // t0 + k·1 ms with t0 = kT0 + 1 ms (one subinterval after the loop starts). Each read takes
  // 0.3 ms: a loop that slept a subinterval from its last wake-up would drift by 0.3 ms a tick.
  io_.set_default_traffic(SensorTraffic::silence());
  io_.set_read_cost_ns(300 * kUs);
  const std::uint64_t ticks = run(LoopMode::realtime, 50);

  EXPECT_EQ(ticks, 50U) << "max_ticks ends the loop although the app has not finished";
  ASSERT_EQ(io_.read_times().size(), 50U);
  ASSERT_EQ(clock_.sleep_targets().size(), 50U);
  for (std::size_t k = 0; k < 50; ++k) {
    const std::int64_t due = kT0 + static_cast<std::int64_t>(k + 1) * kMs;
    EXPECT_EQ(clock_.sleep_targets()[k], due) << "tick " << k;
    EXPECT_EQ(io_.read_times()[k], due) << "tick " << k;
  }
  EXPECT_EQ(stats_.ticks, 50U);
  EXPECT_EQ(stats_.subinterval_overruns, 0U);
  EXPECT_EQ(stats_.sample_deadline_misses, 0U);
  EXPECT_EQ(stats_.wakeup_latency_us.count(), 50U);
  EXPECT_EQ(stats_.wakeup_latency_us.max_us(), 0.0);
  EXPECT_EQ(stats_.compute_us.count(), 0U) << "no sample tick runs while waiting for the plant";
  EXPECT_EQ(clock_.yields(), 0U);
  EXPECT_TRUE(io_.commands().empty());
  EXPECT_TRUE(io_.syncs().empty()) << "no SYNC in real time";
}

TEST_F(ControlLoopTest, RealTimeScheduleStartsWhenThePlantAppears) {
  // Ticks 0..2 wait (due at kT0 + 1, 2, 3 ms); the plant appears at tick 3 (due kT0 + 4 ms).
  // Its command goes out after the 0.3 ms read, at kT0 + 4.3 ms, and the stroke's schedule
  // starts there: tick k ≥ 4 is due at kT0 + 4.3 ms + (k − 3)·1 ms.
  io_.script_reads(0, 2, SensorTraffic::silence());
  io_.set_read_cost_ns(300 * kUs);
  ASSERT_EQ(run(LoopMode::realtime, 40), 40U);
  ASSERT_EQ(io_.read_times().size(), 40U);
  for (std::size_t k = 0; k <= 3; ++k) {
    EXPECT_EQ(io_.read_times()[k], kT0 + static_cast<std::int64_t>(k + 1) * kMs) << "tick " << k;
  }
  for (std::size_t k = 4; k < 40; ++k) {
    EXPECT_EQ(io_.read_times()[k], kT0 + 4 * kMs + 300 * kUs + static_cast<std::int64_t>(k - 3) * kMs) << "tick " << k;
  }
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{3, 13, 23, 33}));
  EXPECT_EQ(stats_.subinterval_overruns, 0U);
  EXPECT_EQ(stats_.compute_us.count(), 4U);
  EXPECT_EQ(stats_.compute_us.max_us(), 300.0) << "start of a sample tick → its command sent: the 0.3 ms read";
}

TEST_F(ControlLoopTest, ALateTickRunsAtOnceAndTheBacklogIsCaughtUpBackToBackWithYields) {
  // Plant there from tick 0 (its command at kT0 + 1 ms keeps the schedule: tick k due at
  // kT0 + (k + 1) ms). Tick 20 (due kT0 + 21 ms) wakes 3.5 ms late. Ticks 20, 21, 22 then start
  // at once, 3.5, 2.5 and 1.5 ms late: three overruns, each followed by a yield. Tick 23 is
  // 0.5 ms late, within one subinterval: no overrun. Tick 24 is on schedule again.
  clock_.script_late_wakeup(20, 3500 * kUs);
  ASSERT_EQ(run(LoopMode::realtime, 40), 40U);

  const std::int64_t stalled = kT0 + 21 * kMs + 3500 * kUs;
  ASSERT_EQ(io_.read_times().size(), 40U) << "no tick is skipped";
  for (std::size_t k = 20; k <= 23; ++k) EXPECT_EQ(io_.read_times()[k], stalled) << "tick " << k;
  EXPECT_EQ(io_.read_times()[24], kT0 + 25 * kMs);
  EXPECT_EQ(io_.read_times()[19], kT0 + 20 * kMs);
  EXPECT_EQ(stats_.subinterval_overruns, 3U);
  EXPECT_EQ(clock_.yields(), 3U);
  EXPECT_EQ(stats_.sample_deadline_misses, 0U) << "tick 20's command is 3.5 ms late, within the 10 ms sample";
  EXPECT_EQ(stats_.wakeup_latency_us.max_us(), 3500.0);
  EXPECT_EQ(stats_.wakeup_latency_us.count(), 40U);
  EXPECT_EQ(stats_.ticks, 40U);

  // The order on the ports: each caught-up tick is sleep → yield → read.
  const std::vector<std::size_t> reads = trace_.positions(PortCall::read_sensors);
  const auto& e = trace_.entries();
  for (std::size_t k = 20; k <= 22; ++k) {
    ASSERT_GE(reads[k], 2U);
    EXPECT_EQ(e[reads[k] - 1].call, PortCall::yield) << "tick " << k;
    EXPECT_EQ(e[reads[k] - 2].call, PortCall::sleep_until) << "tick " << k;
  }
  EXPECT_EQ(e[reads[23] - 1].call, PortCall::sleep_until) << "tick 23 is back within a subinterval: no yield";
}

TEST_F(ControlLoopTest, CaughtUpTicksDoNotCountTowardsTheSensorWatchdog) {
  // The plant goes silent from tick 20, and the controller stalls at the same moment: tick 20
  // wakes 3.5 ms late, so ticks 20, 21, 22 are caught up (see the test above) and do not count.
  // The watchdog then counts ticks 23, 24, 25: sensor_timeout at tick 25, not 22.
  io_.script_reads(20, 1000, SensorTraffic::silence());
  clock_.script_late_wakeup(20, 3500 * kUs);
  run(LoopMode::realtime, 60);
  EXPECT_EQ(rig_->app().fault(), FaultCode::sensor_timeout);
  EXPECT_EQ(rig_->app().fault_tick(), 25U);
  EXPECT_EQ(rig_->app().fault_catch_up_ticks(), 3U);
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20}));
}

TEST_F(ControlLoopTest, ACommandMoreThanOneSamplePeriodLateIsASampleDeadlineMiss) {
  // Plant there from tick 0: tick k due at kT0 + (k + 1) ms.
  // Tick 40 (a sample tick) wakes 10.5 ms late: its command leaves 10.5 ms after the sample's
  // scheduled start, more than the 10 ms sample period: one miss. Ticks 40..49 are 10.5 … 1.5 ms
  // late (10 overruns); tick 50 is 0.5 ms late (no overrun, its command in time).
  // Tick 80 wakes exactly 10 ms late: not more than a sample period, so no miss; ticks 80..88
  // are 10 … 2 ms late (9 overruns), tick 89 exactly 1 ms late (not more: no overrun).
  clock_.script_late_wakeup(40, 10'500 * kUs);
  clock_.script_late_wakeup(80, 10'000 * kUs);
  ASSERT_EQ(run(LoopMode::realtime, 100), 100U);
  EXPECT_EQ(stats_.sample_deadline_misses, 1U);
  EXPECT_EQ(stats_.subinterval_overruns, 19U);
  EXPECT_EQ(clock_.yields(), 19U);
  EXPECT_EQ(stats_.wakeup_latency_us.max_us(), 10'500.0);
  EXPECT_EQ(stats_.compute_us.count(), 10U) << "sample ticks 0, 10, …, 90";
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90}));
  EXPECT_EQ(io_.read_times().size(), 100U);
}

TEST_F(ControlLoopTest, RealTimeRunsAWholeDigAndEndsWhenTheAppFinishes) {
  const std::uint64_t ticks = run(LoopMode::realtime, 100'000);
  EXPECT_EQ(ticks, kDigTicks);
  EXPECT_EQ(stats_.ticks, kDigTicks);
  EXPECT_EQ(rig_->app().state(), ControllerState::finished);
  EXPECT_TRUE(rig_->app().completed());
  EXPECT_EQ(io_.commands().size(), 220U);
  EXPECT_EQ(stats_.compute_us.count(), 220U);
  EXPECT_EQ(stats_.subinterval_overruns, 0U);
  EXPECT_EQ(stats_.sample_deadline_misses, 0U);
  EXPECT_EQ(clock_.peek_ns(), kT0 + static_cast<std::int64_t>(kDigTicks) * kMs)
      << "the last tick is due at kT0 + 2192 ms";
}

class ControlLoopStopTest : public ControlLoopTest, public ::testing::WithParamInterface<LoopMode> {};

TEST_P(ControlLoopStopTest, AStopRequestEndsTheLoopAtItsNextTickWithItsStatusOnTheBus) {
  volatile std::sig_atomic_t stop = 1;  // as SIGTERM before the first tick leaves it
  EXPECT_EQ(run(GetParam(), 100'000, &stop), 1U) << "one tick";
  EXPECT_EQ(rig_->app().state(), ControllerState::safe_hold);
  EXPECT_EQ(rig_->app().fault(), FaultCode::stop_requested);
  EXPECT_TRUE(io_.commands().empty());
  EXPECT_TRUE(io_.syncs().empty()) << "no SYNC: a stopping controller asks the plant for nothing";
  EXPECT_TRUE(io_.set_requests().empty()) << "and waits for nothing";
  ASSERT_FALSE(io_.statuses().empty());
  EXPECT_EQ(io_.statuses().back().report.fault, FaultCode::stop_requested);
}

INSTANTIATE_TEST_SUITE_P(BothModes, ControlLoopStopTest, ::testing::Values(LoopMode::realtime, LoopMode::lockstep),
                         [](const ::testing::TestParamInfo<LoopMode>& mode) {
                           return mode.param == LoopMode::realtime ? "realtime" : "lockstep";
                         });

// --- lockstep ------------------------------------------------------------------------------------

TEST_F(ControlLoopTest, LockstepSendsSyncBeforeEachWaitAndEachCommandBeforeTheNextSync) {
  // Each set arrives 0.1 ms after it was waited for. Tick 0 asks for the initial state with
  // SYNC(0), takes set 0 (the plant appears: hold) and sends the command of sample 0. Every
  // later sample period is asked for at once, after its previous command: SYNC(1..10),
  // SYNC(11..20), …, SYNC(2181..2190), and with the hand-over SYNC(2191..2200), of which
  // set 2191 carries the plant's locked answer.
  io_.set_round_trip_ns(100 * kUs);
  const std::uint64_t ticks = run(LoopMode::lockstep, 100'000);
  ASSERT_EQ(ticks, kDigTicks);
  EXPECT_EQ(rig_->app().state(), ControllerState::finished);
  EXPECT_TRUE(rig_->app().handover_confirmed());

  const auto& syncs = io_.syncs();
  ASSERT_EQ(syncs.size(), 221U);
  EXPECT_EQ(syncs[0].first_tick, 0U);
  EXPECT_EQ(syncs[0].last_tick, 0U);
  for (std::uint32_t m = 0; m < 220; ++m) {
    EXPECT_EQ(syncs[m + 1].first_tick, 10 * m + 1) << "burst " << m + 1;
    EXPECT_EQ(syncs[m + 1].last_tick, 10 * m + 10) << "burst " << m + 1;
  }
  const auto& requests = io_.set_requests();
  ASSERT_EQ(requests.size(), kDigTicks);
  for (std::size_t k = 0; k < requests.size(); ++k) {
    ASSERT_EQ(requests[k].subinterval, k) << "tick k waits for the plant's set k";
    ASSERT_EQ(requests[k].answer, hal::io::SensorSetStatus::complete);
  }
  EXPECT_EQ(io_.unrequested_set_waits(), 0U) << "no wait for a set before its SYNC was sent";

  // On the trace: the command of sample 10m, then SYNC(10m + 1 ..), then the wait for set 10m + 1.
  const auto& e = trace_.entries();
  const std::vector<std::size_t> commands = trace_.positions(PortCall::send_command);
  const std::vector<std::size_t> bursts = trace_.positions(PortCall::send_syncs);
  const std::vector<std::size_t> waits = trace_.positions(PortCall::read_sensor_set);
  ASSERT_EQ(commands.size(), 220U);
  EXPECT_LT(bursts[0], waits[0]) << "SYNC(0) before the wait for set 0";
  for (std::size_t m = 0; m < 220; ++m) {
    EXPECT_LT(commands[m], bursts[m + 1]) << "the command of sample " << m << " before SYNC(" << 10 * m + 1 << ")";
    EXPECT_EQ(e[bursts[m + 1]].first, 10 * m + 1);
    EXPECT_LT(bursts[m + 1], waits[10 * m + 1]);
  }
  EXPECT_EQ(command_ticks().back(), 2190U);

  // Statistics on every 16th of the 220 sample periods (0, 16, …, 208: 14): its wall time,
  // from the clock read at its boundary to the one at the next boundary, the ten sets of its
  // burst at 0.1 ms each (the fake computes in no time), so 14 periods of 1 ms; and the
  // compute time after its control step. No schedule, hence no overrun and no deadline miss.
  EXPECT_EQ(stats_.ticks, kDigTicks);
  EXPECT_EQ(stats_.wakeup_latency_us.count(), 14U);
  EXPECT_EQ(stats_.wakeup_latency_us.percentile(0.01), 1000.0);
  EXPECT_EQ(stats_.wakeup_latency_us.max_us(), 1000.0);
  EXPECT_EQ(stats_.compute_us.count(), 14U);
  EXPECT_EQ(stats_.subinterval_overruns, 0U);
  EXPECT_EQ(stats_.sample_deadline_misses, 0U);
  EXPECT_EQ(clock_.peek_ns(), kT0 + static_cast<std::int64_t>(kDigTicks) * 100 * kUs);
}

TEST_F(ControlLoopTest, LockstepReadsTheClockOnlyForItsStatisticsAndLogsTheMachinesTime) {
  // No wait times out here, so the loop reads the clock only at its start (twice: the wall
  // time's origin and the first wait's), for the statistics (3 reads on each of 14 sample
  // periods: 42) and at its end, not per sample (220). Every wait's budget is still the whole reply timeout. The log's time is the
  // machine's: the plant subinterval of the reading times 1 ms.
  io_.set_round_trip_ns(100 * kUs);
  ASSERT_EQ(run(LoopMode::lockstep, 100'000), kDigTicks);
  EXPECT_EQ(clock_.reads(), 2U + 42U + 1U);
  for (const test_support::SetRequest& r : io_.set_requests()) {
    ASSERT_EQ(r.deadline_ns - r.now_ns, kReplyTimeout_ns) << "set " << r.subinterval;
  }
  const auto records = rig_->log().records();
  ASSERT_EQ(records.size(), 220U);
  for (const app::ControllerSampleRecord& r : records) {
    ASSERT_EQ(r.time_ns, r.source_tick * kSubinterval_ns) << "task sample " << r.task_sample;
  }
}

TEST_F(ControlLoopTest, LockstepCountsAReplyTimeoutAsMissingSensors) {
  // Set 31 never comes. Tick 31 sends SYNC(31..40) and waits for set 31 until the burst's
  // deadline, 0.2 s later; ticks 32 and 33 wait for set 31 again (the plant has not moved on),
  // within the same deadline. Three ticks without a set: sensor_timeout at tick 33.
  io_.set_round_trip_ns(100 * kUs);
  io_.script_set(31, SetAnswer::times_out());
  io_.script_reads(0, 1000, SensorTraffic::silence());  // nor anything for the drains of safe hold
  const std::uint64_t ticks = run(LoopMode::lockstep, 100'000);
  EXPECT_EQ(rig_->app().fault(), FaultCode::sensor_timeout);
  EXPECT_EQ(rig_->app().fault_tick(), 33U);
  EXPECT_EQ(rig_->app().last_complete_tick(), 30U);

  const auto& requests = io_.set_requests();
  ASSERT_EQ(requests.size(), 34U) << "ticks 0..33 wait for sets; safe hold waits for none";
  for (std::size_t k = 31; k <= 33; ++k) {
    EXPECT_EQ(requests[k].subinterval, 31U) << "tick " << k;
    EXPECT_EQ(requests[k].answer, hal::io::SensorSetStatus::timeout) << "tick " << k;
  }
  const auto& syncs = io_.syncs();
  ASSERT_EQ(syncs.size(), 5U) << "SYNC(0), (1..10), (11..20), (21..30), (31..40), and none in safe hold";
  EXPECT_EQ(syncs.back().first_tick, 31U);
  EXPECT_EQ(syncs.back().last_tick, 40U);
  // The burst's deadline is counted from the loop's last clock reading (it reads none per
  // sample), at most 16 samples before it asked: the first wait's budget is the whole reply
  // timeout, the wait ends 0.2 s after the request, and ticks 32 and 33 find the deadline passed.
  const std::int64_t asked = syncs.back().time_ns;
  EXPECT_LE(requests[31].deadline_ns, asked + kReplyTimeout_ns);
  EXPECT_EQ(requests[31].deadline_ns - requests[31].now_ns, kReplyTimeout_ns);
  EXPECT_EQ(requests[32].deadline_ns, requests[31].deadline_ns);
  EXPECT_EQ(requests[33].deadline_ns, requests[31].deadline_ns);
  EXPECT_EQ(requests[32].time_ns, asked + kReplyTimeout_ns) << "the first wait lasted the whole reply timeout";
  EXPECT_EQ(requests[33].time_ns, asked + kReplyTimeout_ns) << "the second found the deadline passed";
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20, 30}));

  // Safe hold: one subinterval's sleep per tick, status for three heartbeats (300 ticks).
  EXPECT_EQ(ticks, 334U);
  EXPECT_EQ(io_.read_times().size(), 300U) << "ticks 34..333 drain the bus without waiting";
  EXPECT_EQ(clock_.sleep_targets().size(), 301U) << "ticks 33..333";
  for (std::size_t i = 0; i < clock_.sleep_targets().size(); ++i) {
    const std::int64_t slept_from = i == 0 ? asked + kReplyTimeout_ns : clock_.wake_times()[i - 1];
    ASSERT_EQ(clock_.sleep_targets()[i], slept_from + kSubinterval_ns) << "safe-hold sleep " << i;
  }
}

TEST_F(ControlLoopTest, LockstepTakesTheNextSetAfterASkippedOne) {
  // Set 45 is skipped (one frame rejected, set 46 already there): tick 45 counts as missing,
  // tick 46 waits for set 46, and both sides stay in step through the whole dig.
  io_.script_set(45, SetAnswer::skipped());
  const std::uint64_t ticks = run(LoopMode::lockstep, 100'000);
  ASSERT_EQ(ticks, kDigTicks);
  EXPECT_EQ(rig_->app().fault(), FaultCode::none);
  const auto& requests = io_.set_requests();
  ASSERT_EQ(requests.size(), kDigTicks);
  for (std::size_t k = 0; k < requests.size(); ++k) ASSERT_EQ(requests[k].subinterval, k);
  EXPECT_EQ(requests[45].answer, hal::io::SensorSetStatus::skipped);
  EXPECT_EQ(io_.syncs().size(), 221U) << "no SYNC is repeated for the skipped set";
  EXPECT_EQ(io_.unrequested_set_waits(), 0U);
}

TEST_F(ControlLoopTest, LockstepAsksForTheInitialStateAgainAfterEachReplyTimeout) {
  // The plant starts late: the first two waits for set 0 time out. SYNC(0) goes out at kT0,
  // and again 0.2 s and 0.4 s later; the third answer comes: hold from tick 2.
  io_.script_set_call(0, SetAnswer::times_out());
  io_.script_set_call(1, SetAnswer::times_out());
  ASSERT_EQ(run(LoopMode::lockstep, 30), 30U) << "max_ticks honoured in lockstep";
  const auto& syncs = io_.syncs();
  ASSERT_GE(syncs.size(), 4U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(syncs[i].first_tick, 0U);
    EXPECT_EQ(syncs[i].last_tick, 0U);
    EXPECT_EQ(syncs[i].time_ns, kT0 + static_cast<std::int64_t>(i) * kReplyTimeout_ns) << "SYNC(0) number " << i;
  }
  EXPECT_EQ(syncs[3].first_tick, 1U);
  EXPECT_EQ(syncs[3].last_tick, 10U);
  EXPECT_EQ(rig_->app().hold_start_tick(), 2U);
  EXPECT_EQ(io_.set_requests().size(), 30U);
  EXPECT_EQ(io_.set_requests()[2].subinterval, 0U);
  EXPECT_EQ(io_.set_requests()[3].subinterval, 1U);
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{2, 12, 22}));
}

TEST_F(ControlLoopTest, LockstepGivesUpOnAPlantThatNeverAnswersAfterPlantWaitTimeout) {
  // docs/RUNTIME.md: the plant never appearing within runtime.plant_wait_timeout_s (10 s) is a
  // heartbeat_timeout. In lockstep every wait for the absent plant lasts a reply timeout
  // (0.2 s), so 10 s are 50 waits: the fault must come once 10 s have passed on the loop
  // clock (the first wait ends at kT0 + 0.2 s, where the app first sees the time), not after
  // 10 000 waits (2000 s).
  io_.set_default_traffic(SensorTraffic::silence());
  io_.script_set(0, SetAnswer::times_out());
  run(LoopMode::lockstep, 100'000);
  EXPECT_EQ(rig_->app().fault(), FaultCode::heartbeat_timeout);
  const std::vector<test_support::StatusRecord>& statuses = io_.statuses();
  std::int64_t fault_reported_ns = -1;
  for (const test_support::StatusRecord& s : statuses) {
    if (s.report.fault == FaultCode::heartbeat_timeout) {
      fault_reported_ns = s.time_ns;
      break;
    }
  }
  ASSERT_GE(fault_reported_ns, 0) << "heartbeat_timeout was never reported";
  EXPECT_EQ(fault_reported_ns, kT0 + 10 * 1000 * kMs + kReplyTimeout_ns);
  EXPECT_EQ(rig_->app().fault_tick(), 50U) << "the 51st wait ends at kT0 + 10.2 s, 10 s after the first";
  EXPECT_TRUE(io_.commands().empty());
}

}  // namespace
}  // namespace excavator::app
