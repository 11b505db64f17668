// PlantNode at its ports (plant_sim/plant_node.hpp, docs/RUNTIME.md "The plant"): the default
// machine behind a scripted PlantIo, paced by a fake ticker (real time) or by scripted SYNCs
// (lockstep) on a fake clock. Valves closed until the first command; locked after
// runtime.command_timeout_subintervals without a command (on-schedule subintervals only), at
// once when the controller reports safe_hold, after lockstep_command_timeout_s of lockstep
// silence; exit exit_after_lock_ns after the lock; one subinterval per SYNC in lockstep. Every
// step and time is worked out by hand from config/default.toml in the test.
#include "plant_sim/plant_node.hpp"

#include <csignal>
#include <cstdint>
#include <gtest/gtest.h>
#include <memory>
#include <stdexcept>
#include <vector>

#include "tests/support/controller_rig.hpp"
#include "tests/support/fake_loop_clock.hpp"
#include "tests/support/fake_plant_ticker.hpp"
#include "tests/support/port_printing.hpp"
#include "tests/support/port_trace.hpp"
#include "tests/support/scripted_plant_io.hpp"

namespace excavator::plant {
namespace {

using hal::io::ControllerState;
using hal::io::FaultCode;
using hal::io::PlantState;
using test_support::FakeLoopClock;
using test_support::FakePlantTicker;
using test_support::PlantTraffic;
using test_support::PortTrace;
using test_support::ScriptedPlantIo;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kUs = 1'000;
constexpr std::int64_t kT0 = 3'000 * kMs;

// config/default.toml, by hand (SetUp checks that the file still says so):
constexpr std::int64_t kSubinterval_ns = 1 * kMs;        // [timing] subinterval_s = 0.001
constexpr int kCommandTimeout = 18;                      // [runtime] command_timeout_subintervals
constexpr std::int64_t kLockstepSilence_ns = 200 * kMs;  // lockstep_command_timeout_s = 0.20
constexpr int kStatusPeriod = 100;                       // status_period_s 0.10 / 0.001
// excavator-plant exits three heartbeats after the lock: 3 × 0.10 s = 300 subintervals.
constexpr std::int64_t kExitAfterLock_ns = 300 * kMs;
// Far more than any test needs: a node that never ends on its own is stopped there.
constexpr std::uint64_t kDrainLimit = 100'000;

class PlantNodeTest : public ::testing::Test {
 protected:
  PlantNodeTest() : clock_(kT0, &trace_), io_(clock_, trace_), ticker_(clock_, trace_) {
    io_.stop_after(kDrainLimit, &stop_);
  }

  void SetUp() override {
    const config::DigConfiguration& c = test_support::default_configuration();
    ASSERT_EQ(c.timing.subinterval_s, 0.001);
    ASSERT_EQ(c.runtime.command_timeout_subintervals, 18);
    ASSERT_EQ(c.runtime.lockstep_command_timeout_s, 0.20);
    ASSERT_EQ(c.runtime.status_period_s, 0.10);
    const std::unique_ptr<control::DesiredTrajectory> plan =
        test_support::plan_stroke(c, config::Scenario::homogeneous);
    initial_theta_rad_ = plan->at(0).theta_rad;
    machine_ = std::make_unique<ExcavatorPlant>(c.plant, config::plant_soil(c.soil, config::Scenario::homogeneous),
                                                c.timing.subinterval_s, initial_theta_rad_);
  }

  PlantRunReport run(PlantMode mode, std::uint64_t max_steps) {
    PlantNodeSettings s;
    s.mode = mode;
    s.subinterval_ns = kSubinterval_ns;
    s.command_timeout_subintervals = kCommandTimeout;
    s.lockstep_command_timeout_ns = kLockstepSilence_ns;
    s.status_period_subintervals = kStatusPeriod;
    s.exit_after_lock_ns = kExitAfterLock_ns;
    s.max_steps = max_steps;
    s.sensor_faults = settings_faults_;
    log_storage_.resize(static_cast<std::size_t>(max_steps) + 2);
    log_ = std::make_unique<PlantLog>(log_storage_);
    PlantNode node(*machine_, io_, *log_, clock_, ticker_, s);
    return node.run(&stop_);
  }

  /// The subintervals of the sensor sets sent, in order.
  std::vector<std::uint64_t> published() const {
    std::vector<std::uint64_t> subintervals;
    for (const test_support::SentSensors& s : io_.sensors_sent()) subintervals.push_back(s.subinterval);
    return subintervals;
  }
  /// The first status sent with `state`, or nullptr.
  const test_support::SentPlantStatus* first_status(PlantState state) const {
    for (const test_support::SentPlantStatus& s : io_.statuses()) {
      if (s.report.state == state) return &s;
    }
    return nullptr;
  }

  static std::vector<std::uint64_t> count_up(std::uint64_t first, std::uint64_t last) {
    std::vector<std::uint64_t> v;
    for (std::uint64_t k = first; k <= last; ++k) v.push_back(k);
    return v;
  }

  PortTrace trace_;
  FakeLoopClock clock_;
  ScriptedPlantIo io_;
  FakePlantTicker ticker_;
  model::JointVector initial_theta_rad_ = model::JointVector::Zero();
  std::unique_ptr<ExcavatorPlant> machine_;
  std::vector<PlantStepRecord> log_storage_;
  std::unique_ptr<PlantLog> log_;
  volatile std::sig_atomic_t stop_ = 0;
  SensorFaults settings_faults_;  // none unless a test arms them
};

const hal::io::CylinderForces kZeroCommand = hal::io::CylinderForces::Zero();

// --- real time -----------------------------------------------------------------------------------

TEST_F(PlantNodeTest, TheValvesStayClosedUntilTheFirstCommand) {
  // No command for the first 25 subintervals (longer than the command timeout: a plant that
  // was never commanded has nothing to time out), then one at drain 25.
  io_.script_drain(25, PlantTraffic::command(kZeroCommand));
  const PlantRunReport report = run(PlantMode::realtime, 40);
  EXPECT_EQ(report.exit, PlantExit::max_steps);
  EXPECT_EQ(report.lock_reason, FaultCode::none);
  EXPECT_EQ(machine_->steps(), 40U);

  // The initial state, then one set per step: subintervals 0..40.
  EXPECT_EQ(published(), count_up(0, 40));
  const auto records = log_->records();
  ASSERT_EQ(records.size(), 41U);
  // Record r is the state after r steps; the command opens the valves before step 26.
  for (std::size_t r = 0; r <= 25; ++r) {
    EXPECT_TRUE(records[r].locked) << "record " << r;
    EXPECT_EQ(records[r].state.theta_rad, initial_theta_rad_) << "valves closed: nothing moves (record " << r << ")";
  }
  for (std::size_t r = 26; r <= 40; ++r) EXPECT_FALSE(records[r].locked) << "record " << r;
  EXPECT_NE(records[40].state.theta_rad, initial_theta_rad_) << "with zero cylinder force the arm sinks";

  ASSERT_FALSE(io_.statuses().empty());
  EXPECT_EQ(io_.statuses().front().report.state, PlantState::boot);
  const test_support::SentPlantStatus* running = first_status(PlantState::running);
  ASSERT_NE(running, nullptr);
  EXPECT_EQ(running->drains_before, 26U) << "sent in the pass of drain 25";
  EXPECT_EQ(first_status(PlantState::locked), nullptr);
}

TEST_F(PlantNodeTest, ASensorSilenceOmitsExactlyItsSubintervalsCountedFromTheFirstCommand) {
  // Commands at every drain from drain 5 on: the first opens the valves in the pass before
  // step 6, so the schedule's origin is subinterval 5. Silence 10:3 omits the sets of
  // subintervals 15, 16 and 17; the initial set (0) and all others go out.
  for (std::uint64_t d = 5; d <= 40; ++d) io_.script_drain(d, PlantTraffic::command(kZeroCommand));
  settings_faults_ = parse_sensor_silence("10:3", {});
  run(PlantMode::realtime, 40);
  std::vector<std::uint64_t> expected = count_up(0, 14);
  const std::vector<std::uint64_t> rest = count_up(18, 40);
  expected.insert(expected.end(), rest.begin(), rest.end());
  EXPECT_EQ(published(), expected);
}

TEST_F(PlantNodeTest, FrozenEncodersKeepSendingTheAnglesOfOneSubinterval) {
  // From 10 subintervals after the first command (drain 0: subinterval 0) the encoders report
  // the angles of subinterval 10, while the machine, driven by zero force, sinks on.
  for (std::uint64_t d = 0; d <= 30; ++d) io_.script_drain(d, PlantTraffic::command(kZeroCommand));
  settings_faults_.freeze_encoders_after_subintervals = 10;
  run(PlantMode::realtime, 30);
  const auto& sent = io_.sensors_sent();
  ASSERT_EQ(sent.size(), 31U) << "every set still goes out";
  EXPECT_NE(sent[9].reading.theta_rad, sent[0].reading.theta_rad) << "before: the encoders follow the machine";
  for (std::size_t s = 11; s <= 30; ++s) {
    EXPECT_EQ(sent[s].reading.theta_rad, sent[10].reading.theta_rad) << "subinterval " << s << " is frozen";
  }
  const auto records = log_->records();
  EXPECT_GT((records[30].state.theta_rad - records[10].state.theta_rad).cwiseAbs().maxCoeff(), 1e-4)
      << "the machine itself moved on";
}

TEST(SensorFaultsTest, TheSilenceSpecIsTwoWholeNumbers) {
  const SensorFaults f = parse_sensor_silence("500:3", {});
  EXPECT_EQ(f.silence_after_subintervals, 500U);
  EXPECT_EQ(f.silence_subintervals, 3U);
  EXPECT_FALSE(f.silenced(499));
  EXPECT_TRUE(f.silenced(500));
  EXPECT_TRUE(f.silenced(502));
  EXPECT_FALSE(f.silenced(503));
  for (const char* bad : {"500", "500:", ":3", "a:3", "500:3x", "500:0", "-1:3", "500:3:1"}) {
    EXPECT_THROW((void)parse_sensor_silence(bad, {}), std::invalid_argument) << bad;
  }
}

TEST_F(PlantNodeTest, LocksAfterCommandTimeoutSubintervalsWithoutACommandAndExitsLater) {
  // The one command arrives at drain 0 (before step 1). Passes 1..18 bring none: at the 18th
  // the valves close, before step 19: lock_step 18. The plant exits 300 subintervals (0.3 s)
  // after the lock, at step 318.
  io_.script_drain(0, PlantTraffic::command(kZeroCommand));
  const PlantRunReport report = run(PlantMode::realtime, 10'000);
  EXPECT_EQ(report.exit, PlantExit::command_loss);
  EXPECT_EQ(report.lock_reason, FaultCode::command_timeout);
  EXPECT_EQ(report.last_command_step, 0U);
  EXPECT_EQ(report.lock_step, 18U);
  EXPECT_EQ(report.quiet_subintervals_at_lock, 18);
  // The ticker's first boundary is kT0 + 1 ms (step 0); step s is scheduled s ms later.
  EXPECT_EQ(report.lock_ns, kT0 + 1 * kMs + 18 * kMs);
  EXPECT_EQ(machine_->steps(), 318U);
  EXPECT_EQ(io_.drains(), 318U);
  EXPECT_EQ(report.loop.ticks, 318U);
  EXPECT_EQ(report.loop.subinterval_overruns, 0U);

  const auto records = log_->records();
  ASSERT_EQ(records.size(), 319U);
  for (std::size_t r = 1; r <= 18; ++r) EXPECT_FALSE(records[r].locked) << "record " << r;
  for (std::size_t r = 19; r < records.size(); ++r) {
    ASSERT_TRUE(records[r].locked) << "record " << r;
    ASSERT_EQ(records[r].state.theta_rad, records[18].state.theta_rad) << "the arm holds where it was, record " << r;
  }
  const test_support::SentPlantStatus* locked = first_status(PlantState::locked);
  ASSERT_NE(locked, nullptr);
  EXPECT_EQ(locked->drains_before, 19U) << "sent at once, in the pass of the lock (drain 18)";
  EXPECT_EQ(locked->report.fault, FaultCode::command_timeout);
}

TEST_F(PlantNodeTest, StepsCaughtUpAfterAStallDoNotCountTowardsTheCommandTimeout) {
  // Command at drain 0; wait 10 reports 4 periods (a stall): those 4 steps count as one
  // on-schedule subinterval. Passes 1..9 count 1..9, pass 10 (steps 11..14) counts 10, pass p
  // ≥ 11 counts p and steps once from step p + 3: the 18th count comes at pass 18, step 21.
  io_.script_drain(0, PlantTraffic::command(kZeroCommand));
  ticker_.script_periods(10, 4);
  const PlantRunReport report = run(PlantMode::realtime, 10'000);
  EXPECT_EQ(report.lock_step, 21U);
  EXPECT_EQ(report.quiet_subintervals_at_lock, 18);
  EXPECT_EQ(report.loop.subinterval_overruns, 3U);
  EXPECT_EQ(machine_->steps(), 21U + 300U);
  EXPECT_EQ(report.loop.ticks, 321U);
  EXPECT_EQ(published(), count_up(0, 321)) << "every caught-up step is published";
}

TEST_F(PlantNodeTest, LocksAtOnceWhenTheControllerReportsSafeHold) {
  io_.script_drain(0, PlantTraffic::command(kZeroCommand));
  io_.script_drain(10, PlantTraffic::command(kZeroCommand));
  io_.script_drain(20, PlantTraffic::command(kZeroCommand));
  PlantTraffic safe_hold;
  safe_hold.controller_status = ControllerState::safe_hold;
  safe_hold.controller_fault = FaultCode::sensor_timeout;
  io_.script_drain(25, safe_hold);
  io_.script_drain(30, PlantTraffic::command(kZeroCommand));  // too late: the lock is latched
  const PlantRunReport report = run(PlantMode::realtime, 10'000);
  EXPECT_EQ(report.lock_step, 25U) << "in the pass of drain 25, before step 26";
  EXPECT_EQ(report.quiet_subintervals_at_lock, 4) << "passes 21..24";
  EXPECT_EQ(report.lock_reason, FaultCode::sensor_timeout) << "the controller's reason";
  EXPECT_EQ(report.last_command_step, 20U) << "the command after the lock is not applied";
  EXPECT_EQ(report.exit, PlantExit::command_loss);
  EXPECT_EQ(machine_->steps(), 325U);
  for (std::size_t r = 26; r < log_->records().size(); ++r) ASSERT_TRUE(log_->records()[r].locked) << "record " << r;
}

TEST_F(PlantNodeTest, ALockAfterTheControllerSaidDoneEndsAsDigComplete) {
  io_.script_drain(0, PlantTraffic::command(kZeroCommand));
  io_.script_drain(10, PlantTraffic::command(kZeroCommand));
  PlantTraffic done = PlantTraffic::command(kZeroCommand);
  done.controller_status = ControllerState::done;
  io_.script_drain(20, done);
  const PlantRunReport report = run(PlantMode::realtime, 10'000);
  EXPECT_EQ(report.lock_step, 38U) << "18 quiet passes after the command of drain 20";
  EXPECT_EQ(report.exit, PlantExit::dig_complete);
  EXPECT_EQ(machine_->steps(), 338U);
}

TEST_F(PlantNodeTest, TheControllersHandOverLocksAtOnceWithoutAFaultAndEnds) {
  io_.script_drain(0, PlantTraffic::command(kZeroCommand));
  io_.script_drain(10, PlantTraffic::command(kZeroCommand));
  PlantTraffic finished = PlantTraffic::command(kZeroCommand);
  finished.controller_status = ControllerState::finished;
  io_.script_drain(20, finished);
  const PlantRunReport report = run(PlantMode::realtime, 10'000);
  EXPECT_EQ(report.lock_step, 20U) << "in the pass of drain 20, before step 21";
  EXPECT_EQ(report.lock_reason, FaultCode::none);
  EXPECT_EQ(report.exit, PlantExit::dig_complete);
  EXPECT_EQ(machine_->steps(), 21U) << "that pass's step is the last: the run ends after its frames";
  const test_support::SentPlantStatus* locked = first_status(PlantState::locked);
  ASSERT_NE(locked, nullptr);
  EXPECT_EQ(locked->report.fault, FaultCode::none);
  EXPECT_EQ(locked->drains_before, 21U) << "the confirmation goes out in the same pass";
}

TEST_F(PlantNodeTest, LockstepAnswersTheHandOverBurstThenEnds) {
  io_.script_drain(0, PlantTraffic::sync_burst(1, 0));
  PlantTraffic first = PlantTraffic::sync_burst(10, 10);
  first.command_N = kZeroCommand;
  io_.script_drain(1, first);
  PlantTraffic finished = PlantTraffic::sync_burst(10, 20);
  finished.command_N = kZeroCommand;
  finished.controller_status = ControllerState::finished;
  io_.script_drain(2, finished);
  const PlantRunReport report = run(PlantMode::lockstep, 10'000);
  EXPECT_EQ(report.exit, PlantExit::dig_complete);
  EXPECT_EQ(report.lock_reason, FaultCode::none);
  EXPECT_EQ(report.lock_step, 10U) << "locked before the burst's steps";
  EXPECT_EQ(machine_->steps(), 20U) << "the burst is still answered, so the controller reads its sets";
  EXPECT_EQ(published(), count_up(0, 20));
  EXPECT_EQ(io_.waits(), 3U) << "no wait after the hand-over";
  const test_support::SentPlantStatus* locked = first_status(PlantState::locked);
  ASSERT_NE(locked, nullptr);
  EXPECT_EQ(locked->drains_before, 3U);
}

class PlantNodeStopTest : public PlantNodeTest, public ::testing::WithParamInterface<PlantMode> {};

TEST_P(PlantNodeStopTest, AStopRequestClosesTheValvesAndReportsItBeforeTheEnd) {
  io_.script_drain(0, PlantTraffic::sync_burst(1, 0));
  PlantTraffic command = PlantTraffic::sync_burst(10, 10);
  command.command_N = kZeroCommand;
  io_.script_drain(1, command);
  PlantTraffic more = PlantTraffic::sync_burst(10, 20);
  more.command_N = kZeroCommand;
  io_.script_drain(2, more);
  io_.stop_after(3, &stop_);  // SIGTERM while running, before any silence could lock
  const PlantRunReport report = run(GetParam(), 10'000);
  EXPECT_EQ(report.exit, PlantExit::stopped);
  EXPECT_EQ(report.lock_reason, FaultCode::stop_requested);
  ASSERT_FALSE(io_.statuses().empty());
  EXPECT_EQ(io_.statuses().back().report.state, PlantState::locked);
  EXPECT_EQ(io_.statuses().back().report.fault, FaultCode::stop_requested);
}

INSTANTIATE_TEST_SUITE_P(BothModes, PlantNodeStopTest, ::testing::Values(PlantMode::realtime, PlantMode::lockstep),
                         [](const ::testing::TestParamInfo<PlantMode>& mode) {
                           return mode.param == PlantMode::realtime ? "realtime" : "lockstep";
                         });

TEST_F(PlantNodeTest, StopsAtMaxStepsOrWhenAskedTo) {
  io_.script_drain(0, PlantTraffic::command(kZeroCommand));
  EXPECT_EQ(run(PlantMode::realtime, 7).exit, PlantExit::max_steps);
  EXPECT_EQ(machine_->steps(), 7U);
  stop_ = 1;
  EXPECT_EQ(run(PlantMode::realtime, 100).exit, PlantExit::stopped);
  EXPECT_EQ(machine_->steps(), 7U) << "a stop request is honoured before the next step";
}

// --- lockstep ------------------------------------------------------------------------------------

TEST_F(PlantNodeTest, LockstepStepsExactlyOneSubintervalPerSync) {
  io_.set_input_latency_ns(50 * kUs);
  io_.script_drain(0, PlantTraffic::sync_burst(1, 0));  // SYNC(0): the initial state
  PlantTraffic first = PlantTraffic::sync_burst(1, 1);
  first.command_N = kZeroCommand;
  io_.script_drain(1, first);                             // the first command, SYNC(1)
  io_.script_drain(2, PlantTraffic::sync_burst(10, 11));  // SYNC(2..11)
  io_.script_drain(3, PlantTraffic::sync_burst(1, 11));   // SYNC(11) again: a duplicate
  io_.script_drain(4, PlantTraffic::sync_burst(2, 15));   // SYNC(14), SYNC(15): 12, 13 were lost
  io_.script_drain(5, PlantTraffic::sync_burst(10, 25));  // SYNC(16..25), still no new command
  // Then silence.
  const PlantRunReport report = run(PlantMode::lockstep, 10'000);

  EXPECT_EQ(machine_->steps(), 25U) << "one step per SYNC tick, the lost ones caught up";
  EXPECT_EQ(published(), count_up(0, 25)) << "one sensor set per subinterval, in order";
  EXPECT_EQ(report.duplicate_syncs, 1U);
  EXPECT_EQ(report.skipped_syncs, 2U);
  EXPECT_EQ(report.loop.ticks, 25U);
  // One bus call per answered burst: the initial set, 1, 10, 4, 10 (the passes that had no
  // set to send, the duplicate's among them, flush nothing or a status frame alone).
  std::vector<std::uint64_t> sets_per_flush;
  for (const std::uint64_t sets : io_.flushed_sets()) {
    if (sets > 0) sets_per_flush.push_back(sets);
  }
  EXPECT_EQ(sets_per_flush, (std::vector<std::uint64_t>{1, 1, 10, 4, 10}));

  // The only command came before step 1 (last_command_step 0); in the catch-up of drain 5
  // the 18th subinterval without one closes the valves before step 19.
  EXPECT_EQ(report.last_command_step, 0U);
  EXPECT_EQ(report.lock_step, 18U);
  EXPECT_EQ(report.lock_reason, FaultCode::command_timeout);
  const auto records = log_->records();
  ASSERT_EQ(records.size(), 26U);
  EXPECT_TRUE(records[0].locked);
  for (std::size_t r = 1; r <= 18; ++r) EXPECT_FALSE(records[r].locked) << "record " << r;
  for (std::size_t r = 19; r <= 25; ++r) EXPECT_TRUE(records[r].locked) << "record " << r;

  // Six rounds with input (50 µs each), then silent waits of 0.2 s: the lock was at the time
  // of round 5; the plant exits at the first wait ending 0.3 s or more after it, two waits on.
  const std::int64_t round5 = kT0 + 6 * 50 * kUs;
  EXPECT_EQ(report.lock_ns, round5);
  EXPECT_EQ(report.exit, PlantExit::command_loss);
  EXPECT_EQ(io_.waits(), 8U);
  EXPECT_EQ(clock_.peek_ns(), round5 + 2 * kLockstepSilence_ns);
  const test_support::SentPlantStatus* locked = first_status(PlantState::locked);
  ASSERT_NE(locked, nullptr);
  EXPECT_EQ(locked->drains_before, 6U) << "sent at once, in round 5";
}

TEST_F(PlantNodeTest, LockstepLocksAfterLockstepCommandTimeoutOfSilence) {
  io_.script_drain(0, PlantTraffic::sync_burst(1, 0));
  PlantTraffic first = PlantTraffic::sync_burst(1, 1);
  first.command_N = kZeroCommand;
  io_.script_drain(1, first);
  // Nothing after round 1: the next wait ends at its deadline, 0.2 s later, and that silence
  // locks the valves.
  const PlantRunReport report = run(PlantMode::lockstep, 10'000);
  const std::int64_t round1 = kT0;  // no input latency
  EXPECT_EQ(report.lock_ns, round1 + kLockstepSilence_ns);
  EXPECT_EQ(report.lock_step, 1U);
  EXPECT_EQ(report.lock_reason, FaultCode::command_timeout);
  EXPECT_EQ(report.exit, PlantExit::command_loss);
  EXPECT_EQ(machine_->steps(), 1U) << "no SYNC, no step";
  EXPECT_EQ(clock_.peek_ns(), round1 + kLockstepSilence_ns + 2 * kLockstepSilence_ns)
      << "exit at the first wait ending 0.3 s or more after the lock";
}

}  // namespace
}  // namespace excavator::plant
