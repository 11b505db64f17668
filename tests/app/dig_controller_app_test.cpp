// DigControllerApp, tick by tick: every reaction of its header comment and of docs/RUNTIME.md
// ("Faults and reactions"), the healthy state sequence, the safe-hold latch and the status
// frames. The app is driven the way control_loop.cpp drives it (read, on_tick, send), one tick
// per subinterval on a fake clock, with a scripted ControllerIo; every expected tick is worked
// out by hand from config/default.toml in the test that needs it.
#include "firmware/app/dig_controller_app.hpp"

#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <limits>
#include <memory>
#include <utility>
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
using test_support::PortTrace;
using test_support::RigOptions;
using test_support::ScriptedControllerIo;
using test_support::SensorTraffic;

// config/default.toml, by hand (SetUp checks that the file still says so):
constexpr std::int64_t kSubinterval_ns = 1'000'000;  // [timing] subinterval_s = 0.001
constexpr std::uint64_t kPerSample = 10;             // sample_period_s 0.01 / subinterval_s 0.001
constexpr std::uint64_t kHoldSamples = 10;           // hold_before_dig_s 0.10 / 0.01
constexpr std::uint64_t kPlanSamples = 200;          // [trajectory] duration_s 2.00 / 0.01
constexpr std::uint64_t kHoldAfterSamples = 10;      // hold_after_dig_s 0.10 / 0.01
constexpr std::uint64_t kSensorTimeoutTicks = 3;     // [runtime] sensor_timeout_subintervals
constexpr std::uint64_t kSensorBlackoutTicks = 100;  // [runtime] sensor_blackout_subintervals
constexpr std::uint64_t kStatusPeriodTicks = 100;    // status_period_s 0.10 / 0.001
constexpr std::uint64_t kPlantWaitTicks = 10'000;    // plant_wait_timeout_s 10.0 / 0.001

// Task ticks (from the hold's first tick) of the transitions of a dig: the hold lasts
// kHoldSamples samples; the plan's last sample k = 199 is task sample 10 + 199 = 209, where
// the state becomes done; kHoldAfterSamples samples later (task sample 219) the app finishes.
constexpr std::uint64_t kDigStartTaskTick = kHoldSamples * kPerSample;
constexpr std::uint64_t kDoneTaskTick = (kHoldSamples + kPlanSamples - 1) * kPerSample;
constexpr std::uint64_t kFinishTaskTick = kDoneTaskTick + kHoldAfterSamples * kPerSample;
static_assert(kDigStartTaskTick == 100 && kDoneTaskTick == 2090 && kFinishTaskTick == 2190);

constexpr std::int64_t kStart_ns = 5'000'000'000;

class DigControllerAppTest : public ::testing::Test {
 protected:
  DigControllerAppTest()
      : rig_(std::make_unique<ControllerRig>(test_support::stand_still_plant_configuration())),
        clock_(kStart_ns, &trace_),
        io_(clock_, trace_, rig_->start_reading()) {}

  void SetUp() override {
    const config::DigConfiguration& c = rig_->config();
    ASSERT_EQ(c.timing.subinterval_s, 0.001);
    ASSERT_EQ(c.timing.subintervals_per_sample(), 10);
    ASSERT_EQ(c.timing.hold_before_dig_samples, 10);
    ASSERT_EQ(c.timing.hold_after_dig_samples, 10);
    ASSERT_EQ(rig_->plan().samples(), 200U);
    ASSERT_EQ(c.runtime.sensor_timeout_subintervals, 3);
    ASSERT_EQ(c.runtime.sensor_blackout_subintervals, 100);
    ASSERT_EQ(c.runtime.status_period_s, 0.10);
    ASSERT_EQ(c.runtime.plant_wait_timeout_s, 10.0);
    ASSERT_EQ(c.nominal.joint_limits.upper_rad(0), 1.0);
  }

  /// A rig whose control law uses `options` (before any tick has run).
  void rebuild(const RigOptions& options) {
    rig_ = std::make_unique<ControllerRig>(test_support::stand_still_plant_configuration(), options);
  }

  DigControllerApp& app() { return rig_->app(); }

  /// One tick as control_loop.cpp runs it: read the sensors, decide, send. On schedule a
  /// subinterval passes before the tick; a caught-up tick follows the previous one at once.
  TickActions run_tick(bool catching_up = false) {
    if (tick_ > 0 && !catching_up) clock_.advance_ns(kSubinterval_ns);
    hal::io::SensorSnapshot sensors;
    io_.read_sensors(sensors);
    const TickActions actions = app().on_tick(tick_, sensors, clock_.now_ns(), catching_up);
    if (actions.send_command) {
      io_.send_command(actions.command_N);
      app().on_command_sent(clock_.now_ns());
    }
    if (actions.send_status) io_.send_status(app().status(0));
    states_.push_back(app().state());
    ++tick_;
    return actions;
  }

  /// Runs ticks until tick `last` (inclusive) has run, or the app has finished.
  void run_through(std::uint64_t last) {
    while (tick_ <= last && !app().finished()) run_tick();
  }

  /// The tick during which each command was sent (the fake counts one read per tick).
  std::vector<std::uint64_t> command_ticks() const {
    std::vector<std::uint64_t> ticks;
    for (const test_support::CommandRecord& c : io_.commands()) ticks.push_back(c.reads_before - 1);
    return ticks;
  }
  std::vector<std::uint64_t> status_ticks() const {
    std::vector<std::uint64_t> ticks;
    for (const test_support::StatusRecord& s : io_.statuses()) ticks.push_back(s.reads_before - 1);
    return ticks;
  }
  /// (tick, state) at every change of state, the state after tick 0 first.
  std::vector<std::pair<std::uint64_t, ControllerState>> transitions() const {
    std::vector<std::pair<std::uint64_t, ControllerState>> changes;
    for (std::size_t t = 0; t < states_.size(); ++t) {
      if (t == 0 || states_[t] != states_[t - 1]) changes.emplace_back(static_cast<std::uint64_t>(t), states_[t]);
    }
    return changes;
  }

  std::unique_ptr<ControllerRig> rig_;
  PortTrace trace_;
  FakeLoopClock clock_;
  ScriptedControllerIo io_;
  std::uint64_t tick_ = 0;
  std::vector<ControllerState> states_;  // after each tick
};

std::vector<std::uint64_t> every_sample_tick(std::uint64_t first, std::uint64_t last) {
  std::vector<std::uint64_t> ticks;
  for (std::uint64_t t = first; t <= last; t += kPerSample) ticks.push_back(t);
  return ticks;
}

TEST_F(DigControllerAppTest, AHealthyScriptRunsBootWaitForPlantHoldDigDone) {
  constexpr std::uint64_t kAppears = 5;  // the plant's first complete set and status
  io_.script_reads(0, kAppears - 1, SensorTraffic::silence());

  EXPECT_EQ(app().state(), ControllerState::boot);
  EXPECT_EQ(app().status(0).state, ControllerState::boot);
  // The fake plant answers the hand-over: from the read after `finished` it reports locked.
  app().start();
  EXPECT_EQ(app().state(), ControllerState::wait_for_plant);
  run_through(kAppears + kFinishTaskTick + 50);

  using Change = std::pair<std::uint64_t, ControllerState>;
  const std::vector<Change> expected{{0, ControllerState::wait_for_plant},
                                     {kAppears, ControllerState::hold},
                                     {kAppears + kDigStartTaskTick, ControllerState::dig},      // 105
                                     {kAppears + kDoneTaskTick, ControllerState::done},         // 2095
                                     {kAppears + kFinishTaskTick, ControllerState::finished}};  // 2195
  EXPECT_EQ(transitions(), expected);
  EXPECT_TRUE(app().finished());
  EXPECT_TRUE(app().completed());
  EXPECT_TRUE(app().handover_confirmed());
  EXPECT_EQ(app().handover_tick(), kAppears + kFinishTaskTick);
  EXPECT_EQ(tick_, 2197U) << "the end pose has been held 0.10 s at tick 5 + 2190 = 2195, and the plant's "
                             "locked answer is read at the next tick";
  EXPECT_EQ(app().fault(), FaultCode::none);
  EXPECT_EQ(app().hold_start_tick(), kAppears);

  // One command per sample from the hold's first tick: 10 hold + 200 plan + 10 end samples.
  EXPECT_EQ(command_ticks(), every_sample_tick(5, 2195));
  ASSERT_EQ(io_.commands().size(), 220U);
  const auto records = rig_->log().records();
  ASSERT_EQ(records.size(), 220U);
  for (std::size_t j = 0; j < records.size(); ++j) {
    const auto sample = static_cast<std::int64_t>(j);
    EXPECT_EQ(records[j].task_sample, sample);
    EXPECT_EQ(records[j].plan_sample, sample - 10);
    EXPECT_EQ(records[j].tick, 10 * j);
    const ControllerState expected_state =
        j < 10 ? ControllerState::hold : (j < 209 ? ControllerState::dig : ControllerState::done);
    EXPECT_EQ(records[j].state, expected_state) << "sample " << j;
    EXPECT_EQ(records[j].output.status, control::ControlStatus::ok) << "sample " << j;
  }
  EXPECT_EQ(rig_->log().dropped(), 0U);
}

TEST_F(DigControllerAppTest, StatusFramesGoAtTheConfiguredPeriodAndAtOnceOnAChangeOfState) {
  constexpr std::uint64_t kAppears = 30;
  io_.script_reads(0, kAppears - 1, SensorTraffic::silence());
  app().start();
  run_through(kAppears + kFinishTaskTick + 50);
  ASSERT_TRUE(app().finished());

  // Tick 0: the first status (wait_for_plant). Tick 30: hold, at once. Then every 100 ticks
  // from 30: 130 (dig begins there too), 230, …, 2030. Tick 30 + 2090 = 2120: done, at once
  // (90 ticks after the last one). Tick 2220: finished, at once (the hand-over), and 2221, the
  // tick that reads the plant's locked answer and ends.
  std::vector<std::uint64_t> expected{0, 30};
  for (std::uint64_t t = 130; t <= 2030; t += kStatusPeriodTicks) expected.push_back(t);
  expected.push_back(2120);
  expected.push_back(2220);
  expected.push_back(2221);
  EXPECT_EQ(status_ticks(), expected);

  const auto& statuses = io_.statuses();
  ASSERT_EQ(statuses.size(), expected.size());
  EXPECT_EQ(statuses[0].report.state, ControllerState::wait_for_plant);
  EXPECT_EQ(statuses[1].report.state, ControllerState::hold);
  EXPECT_EQ(statuses[2].report.state, ControllerState::dig);
  EXPECT_EQ(statuses[statuses.size() - 3].report.state, ControllerState::done);
  EXPECT_EQ(statuses[statuses.size() - 2].report.state, ControllerState::finished);
  EXPECT_EQ(statuses.back().report.state, ControllerState::finished);
  for (const auto& s : statuses) EXPECT_EQ(s.report.fault, FaultCode::none);
}

TEST_F(DigControllerAppTest, AnUnansweredHandOverKeepsCommandingTheEndPoseForThreeHeartbeatsThenEnds) {
  // The plant never reports locked, and stops sending altogether 20 ticks into the hand-over:
  // neither is a fault now. The end pose stays commanded (not logged) until 3 x 100 ticks.
  constexpr std::uint64_t kFinished = kFinishTaskTick;  // the plant is there from tick 0
  io_.answer_handover(false);
  io_.script_reads(kFinished + 20, kFinished + 400, SensorTraffic::silence());
  app().start();
  run_through(kFinished + 400);

  EXPECT_TRUE(app().finished());
  EXPECT_TRUE(app().completed());
  EXPECT_FALSE(app().handover_confirmed());
  EXPECT_EQ(app().fault(), FaultCode::none);
  EXPECT_EQ(app().handover_tick(), kFinished);
  EXPECT_EQ(tick_, kFinished + 301) << "ends at the tick 3 heartbeats (300 ticks) after `finished`";
  // The samples after `finished` (2200 .. 2480; the ending tick 2490 commands nothing) are
  // still commanded, with the end pose's command, but the log keeps the dig's 220.
  const std::vector<std::uint64_t> ticks = command_ticks();
  EXPECT_EQ(ticks, every_sample_tick(0, kFinished + 290));
  ASSERT_GE(io_.commands().size(), 222U);
  EXPECT_EQ(io_.commands()[221].command_N, io_.commands()[220].command_N) << "the end pose, held";
  EXPECT_EQ(rig_->log().records().size(), 220U);
}

TEST_F(DigControllerAppTest, TheHandOverStillLatchesARealFault) {
  constexpr std::uint64_t kFinished = kFinishTaskTick;
  SensorTraffic bad = SensorTraffic::healthy();
  bad.value_out_of_range = true;
  io_.answer_handover(false);
  io_.script_reads(kFinished + 5, kFinished + 5, bad);
  app().start();
  run_through(kFinished + 400);
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::value_out_of_range);
  EXPECT_EQ(app().fault_tick(), kFinished + 5);
  EXPECT_FALSE(app().completed());
}

TEST_F(DigControllerAppTest, AStopRequestMidDigLatchesStopRequestedAndFinishesAtTheNextTick) {
  app().start();
  run_through(500);  // digging
  ASSERT_EQ(app().state(), ControllerState::dig);
  const std::size_t commands = io_.commands().size();
  const std::size_t statuses = io_.statuses().size();
  app().request_stop();
  const TickActions actions = run_tick();  // tick 501
  EXPECT_FALSE(actions.send_command);
  EXPECT_TRUE(actions.send_status);
  EXPECT_TRUE(app().finished());
  EXPECT_FALSE(app().completed());
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::stop_requested);
  EXPECT_EQ(app().fault_tick(), 501U);
  EXPECT_EQ(io_.commands().size(), commands);
  ASSERT_EQ(io_.statuses().size(), statuses + 1);
  EXPECT_EQ(io_.statuses().back().report.state, ControllerState::safe_hold);
  EXPECT_EQ(io_.statuses().back().report.fault, FaultCode::stop_requested);
}

TEST_F(DigControllerAppTest, AStopAfterAFaultKeepsTheFirstFault) {
  SensorTraffic bad = SensorTraffic::healthy();
  bad.value_out_of_range = true;
  io_.script_read(300, bad);
  app().start();
  run_through(310);
  ASSERT_EQ(app().fault(), FaultCode::value_out_of_range);
  app().request_stop();
  run_tick();
  EXPECT_TRUE(app().finished()) << "the stop does not wait out the three heartbeats";
  EXPECT_EQ(app().fault(), FaultCode::value_out_of_range) << "the first fault stays the one reported";
}

TEST_F(DigControllerAppTest, SensorTimeoutAfterExactlyThreeOnScheduleTicksWithoutACompleteSet) {
  io_.script_reads(21, 100, SensorTraffic::silence());  // the plant stops after tick 20
  app().start();
  run_through(22);
  EXPECT_EQ(app().state(), ControllerState::hold) << "two ticks without sensors are tolerated";
  run_tick();  // tick 23: the third on-schedule tick without a complete set
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::sensor_timeout);
  EXPECT_EQ(app().fault_tick(), 20 + kSensorTimeoutTicks);
  EXPECT_EQ(app().last_complete_tick(), 20U);
  EXPECT_EQ(app().fault_catch_up_ticks(), 0U);
  run_through(60);
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20})) << "no command after the fault";
}

TEST_F(DigControllerAppTest, TheLastCompleteSetBeforeTheFaultStaysWhenSetsArriveAgain) {
  io_.script_reads(21, 30, SensorTraffic::silence());  // a gap of ten subintervals, then sets again
  app().start();
  run_through(40);
  EXPECT_EQ(app().fault(), FaultCode::sensor_timeout);
  EXPECT_EQ(app().fault_tick(), 23U);
  EXPECT_EQ(app().last_complete_tick_before_fault(), 20U);
  EXPECT_EQ(app().last_complete_tick(), 40U) << "the plant sends on until it locks";
}

TEST_F(DigControllerAppTest, CaughtUpTicksNeitherAdvanceNorResetTheSensorWatchdog) {
  io_.script_reads(21, 100, SensorTraffic::silence());
  app().start();
  run_through(22);  // ticks 21 and 22 on schedule: count 2
  run_tick(true);   // 23, 24, 25 run back to back after a stall: no time passes, count stays 2
  run_tick(true);
  run_tick(true);
  EXPECT_EQ(app().state(), ControllerState::hold)
      << "a caught-up tick that advanced the count would have tripped the watchdog at tick 23";
  run_tick();  // 26, on schedule: count 3. A caught-up tick that reset it would allow 28.
  EXPECT_EQ(app().fault(), FaultCode::sensor_timeout);
  EXPECT_EQ(app().fault_tick(), 26U);
  EXPECT_EQ(app().fault_catch_up_ticks(), 3U);
  EXPECT_EQ(app().last_complete_tick(), 20U);
}

TEST_F(DigControllerAppTest, AHostLateOnEveryTickStillTimesOutAfterTheBlackoutBound) {
  // A host so loaded that almost every tick runs late: one on-schedule tick, then 49 caught up.
  // The on-schedule count alone would reach 3 only at tick 121; the blackout bound (100 ticks
  // without a complete set, [runtime] sensor_blackout_subintervals) ends it at tick 120.
  io_.script_reads(21, 200, SensorTraffic::silence());
  app().start();
  run_through(20);
  for (int round = 0; round < 2; ++round) {
    run_tick();                                            // ticks 21 and 71: the count becomes 1, then 2
    for (int late = 0; late < 48; ++late) run_tick(true);  // up to ticks 69 and 119
    if (round == 1) {
      EXPECT_EQ(app().fault(), FaultCode::none) << "99 ticks without sensors are tolerated";
    }
    run_tick(true);  // ticks 70 and 120
  }
  EXPECT_EQ(app().fault(), FaultCode::sensor_timeout);
  EXPECT_EQ(app().fault_tick(), 20U + kSensorBlackoutTicks);
  EXPECT_EQ(app().fault_catch_up_ticks(), 98U);
  EXPECT_EQ(app().last_complete_tick(), 20U);
}

TEST_F(DigControllerAppTest, AReadingThatNoLongerFollowsThePlanLatchesFollowingError) {
  // The defaults' limit, 0.05 rad. The scripted plant stands at the start pose, which is what
  // the plan asks for during the hold: its error is zero until the reading is moved.
  rig_ = std::make_unique<ControllerRig>(test_support::default_configuration());
  ASSERT_EQ(rig_->config().runtime.following_error_limit_rad, 0.05);
  app().start();
  run_through(40);
  ASSERT_EQ(app().state(), ControllerState::hold);
  hal::io::SensorReading off = rig_->start_reading();
  off.theta_rad(1) += 0.049;  // the arm, within the limit
  io_.set_reading(off);
  run_through(60);
  EXPECT_EQ(app().fault(), FaultCode::none) << "0.049 rad from the plan is tolerated";
  off.theta_rad(1) += 0.002;  // 0.051 rad: a frozen encoder or a jammed joint
  io_.set_reading(off);
  run_through(75);
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::following_error);
  EXPECT_EQ(app().fault_tick(), 70U) << "at the next sample";
  EXPECT_EQ(command_ticks().back(), 60U) << "the offending sample's command is not sent";
}

TEST_F(DigControllerAppTest, AStaleReadingOfACaughtUpSampleIsNoFollowingError) {
  // After a stall of the host the loop runs its samples back to back on the last reading: the
  // plan has moved on, the machine (stalled too) has not. Only a fresh reading is judged.
  rig_ = std::make_unique<ControllerRig>(test_support::default_configuration());
  app().start();
  run_through(69);
  hal::io::SensorReading off = rig_->start_reading();
  off.theta_rad(1) += 0.06;
  io_.set_reading(off);
  run_tick(true);  // tick 70, a sample, caught up
  EXPECT_EQ(app().fault(), FaultCode::none);
  run_through(80);  // the next sample, on schedule
  EXPECT_EQ(app().fault(), FaultCode::following_error);
  EXPECT_EQ(app().fault_tick(), 80U);
}

TEST_F(DigControllerAppTest, AValueOutOfItsDbcRangeLatchesValueOutOfRange) {
  SensorTraffic out_of_range = SensorTraffic::healthy();
  out_of_range.complete_set = false;  // the link rejects that frame: its set is incomplete
  out_of_range.value_out_of_range = true;
  io_.script_read(34, out_of_range);
  app().start();
  run_through(33);
  EXPECT_EQ(app().state(), ControllerState::hold);
  run_tick();
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::value_out_of_range);
  EXPECT_EQ(app().fault_tick(), 34U);
  run_through(60);
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20, 30}));
  ASSERT_FALSE(io_.statuses().empty());
  EXPECT_EQ(io_.statuses().back().report.fault, FaultCode::value_out_of_range);
}

TEST_F(DigControllerAppTest, AJointReadingMoreThanFiveHundredthsOfARadianOutsideTheBoxIsOutOfRange) {
  // [model.joint_limits]: θ2 ∈ [−1, 1], θ3 ∈ [−2.7, −0.4], θ4 ∈ [−2.8, 0.5] rad. A reading
  // within 0.05 rad beyond a limit is a joint on its end stop; 0.06 rad beyond, a failed encoder.
  const double lower[3] = {-1.0, -2.7, -2.8};
  const double upper[3] = {1.0, -0.4, 0.5};
  for (int joint = 0; joint < 3; ++joint) {
    for (const bool at_upper : {false, true}) {
      for (const double beyond_rad : {0.04, 0.06}) {
        rebuild({});
        ControllerRig& rig = *rig_;
        FakeLoopClock clock(kStart_ns);
        PortTrace trace;
        ScriptedControllerIo io(clock, trace, rig.start_reading());
        hal::io::SensorReading odd = rig.start_reading();
        odd.theta_rad(joint) = at_upper ? upper[joint] + beyond_rad : lower[joint] - beyond_rad;
        SensorTraffic traffic = SensorTraffic::healthy();
        traffic.values = odd;
        io.script_read(15, traffic);
        rig.app().start();
        for (std::uint64_t t = 0; t <= 15; ++t) {
          hal::io::SensorSnapshot s;
          io.read_sensors(s);
          static_cast<void>(rig.app().on_tick(t, s, clock.now_ns()));
          clock.advance_ns(kSubinterval_ns);
        }
        const bool faulted = beyond_rad > 0.05;
        EXPECT_EQ(rig.app().fault(), faulted ? FaultCode::value_out_of_range : FaultCode::none)
            << "theta" << joint + 2 << (at_upper ? " above " : " below ") << "its limit by " << beyond_rad << " rad";
        if (faulted) {
          EXPECT_EQ(rig.app().fault_tick(), 15U);
        }
      }
    }
  }
}

TEST_F(DigControllerAppTest, BusOffLatchesBusOffWhileWaitingForThePlant) {
  SensorTraffic bus_off = SensorTraffic::silence();
  bus_off.bus_off = true;
  io_.script_reads(0, 2, SensorTraffic::silence());
  io_.script_read(3, bus_off);
  app().start();
  run_through(3);
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::bus_off);
  EXPECT_EQ(app().fault_tick(), 3U);
  run_through(50);
  EXPECT_TRUE(io_.commands().empty());
}

TEST_F(DigControllerAppTest, BusOffLatchesBusOffWhileDigging) {
  SensorTraffic bus_off = SensorTraffic::healthy();
  bus_off.bus_off = true;
  io_.script_read(150, bus_off);
  app().start();
  run_through(149);
  EXPECT_EQ(app().state(), ControllerState::dig) << "the dig begins at tick 100";
  run_tick();
  EXPECT_EQ(app().fault(), FaultCode::bus_off);
  EXPECT_EQ(app().fault_tick(), 150U);
  run_through(200);
  EXPECT_EQ(command_ticks(), every_sample_tick(0, 140)) << "tick 150 is a sample tick, but its command is not sent";
}

TEST_F(DigControllerAppTest, ThePlantReportingLockedWhileTheControllerIsActiveLatchesPlantLocked) {
  SensorTraffic locked = SensorTraffic::healthy();
  locked.plant_status = PlantState::locked;
  io_.script_read(42, locked);
  app().start();
  run_through(41);
  EXPECT_EQ(app().state(), ControllerState::hold);
  run_tick();
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::plant_locked);
  EXPECT_EQ(app().fault_tick(), 42U);
  run_through(80);
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20, 30, 40}));
}

TEST_F(DigControllerAppTest, ALockedPlantAtStartUpHasNotAppeared) {
  SensorTraffic locked = SensorTraffic::healthy();
  locked.plant_status = PlantState::locked;
  io_.script_reads(0, 9, locked);  // sensors complete, but the valves are locked
  app().start();
  run_through(9);
  EXPECT_EQ(app().state(), ControllerState::wait_for_plant);
  EXPECT_EQ(app().fault(), FaultCode::none);
  run_tick();  // tick 10: running
  EXPECT_EQ(app().state(), ControllerState::hold);
  EXPECT_EQ(app().hold_start_tick(), 10U);
}

TEST_F(DigControllerAppTest, AControlLawFailureOnASingularGammaLatchesUnreachableTarget) {
  // The boom cylinder's moment arm is ra·rb·sin(θ2 + pin_angle_offset)/L (hydraulic_cylinders):
  // with the offset set to −0.9 rad, Γ's boom entry vanishes at θ2 = 0.9 rad, inside the
  // joint box. The configuration loader refuses such a model, so the test builds it here.
  constexpr double kSingularTheta2_rad = 0.9;
  model::ExcavatorParameters singular = test_support::default_configuration().nominal;
  singular.hydraulics.boom_geometry.pin_angle_offset_rad = -kSingularTheta2_rad;
  rebuild({config::Scenario::homogeneous, singular});
  for (std::size_t k = 0; k <= rig_->plan().samples(); ++k) {
    ASSERT_GT(std::abs(rig_->plan().at(k).theta_rad(0) - kSingularTheta2_rad), 0.05)
        << "the plan itself must stay clear of the singular pose (sample " << k << ")";
  }
  io_.set_reading(rig_->start_reading());
  hal::io::SensorReading at_singularity = rig_->start_reading();
  at_singularity.theta_rad(0) = kSingularTheta2_rad;
  SensorTraffic traffic = SensorTraffic::healthy();
  traffic.values = at_singularity;
  io_.script_read(50, traffic);  // a sample tick: the law runs on this reading

  app().start();
  run_through(49);
  EXPECT_EQ(app().state(), ControllerState::hold);
  run_tick();
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::unreachable_target);
  EXPECT_EQ(app().fault_tick(), 50U);
  run_through(100);
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20, 30, 40})) << "the failed sample sends nothing";
  EXPECT_EQ(rig_->log().records().size(), 5U);
}

TEST_F(DigControllerAppTest, AControlLawFailureOnANonFiniteReadingLatchesUnreachableTarget) {
  hal::io::SensorReading nan_force = rig_->start_reading();
  nan_force.bucket_force.tangential_N = std::numeric_limits<double>::quiet_NaN();
  SensorTraffic traffic = SensorTraffic::healthy();
  traffic.values = nan_force;
  io_.script_read(60, traffic);
  app().start();
  run_through(59);
  EXPECT_EQ(app().state(), ControllerState::hold);
  run_tick();
  EXPECT_EQ(app().fault(), FaultCode::unreachable_target);
  EXPECT_EQ(app().fault_tick(), 60U);
  for (const test_support::CommandRecord& c : io_.commands()) {
    EXPECT_TRUE(c.command_N.allFinite()) << "a NaN never reaches the cylinders";
  }
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20, 30, 40, 50}));
}

TEST_F(DigControllerAppTest, ThePlantNeverAppearingLatchesHeartbeatTimeoutAfterPlantWaitTimeout) {
  io_.set_default_traffic(SensorTraffic::silence());
  app().start();
  run_through(kPlantWaitTicks - 1);  // tick 9999, 9.999 s after tick 0
  EXPECT_EQ(app().state(), ControllerState::wait_for_plant);
  run_tick();  // tick 10 000: 10 s
  EXPECT_EQ(app().state(), ControllerState::safe_hold);
  EXPECT_EQ(app().fault(), FaultCode::heartbeat_timeout);
  EXPECT_EQ(app().fault_tick(), 10'000U);
  // Safe hold is reported for three heartbeats (3 × 100 ticks), then the app finishes.
  run_through(20'000);
  EXPECT_TRUE(app().finished());
  EXPECT_EQ(tick_, 10'301U);
  // Heartbeats every 100 ticks while waiting (0, 100, …, 9900); the fault at 10 000 falls on
  // the same grid; then 10 100, 10 200 and the finishing tick 10 300.
  std::vector<std::uint64_t> expected;
  for (std::uint64_t t = 0; t <= 10'300; t += kStatusPeriodTicks) expected.push_back(t);
  EXPECT_EQ(status_ticks(), expected);
  const auto& statuses = io_.statuses();
  ASSERT_EQ(statuses.size(), 104U);
  EXPECT_EQ(statuses[99].report.state, ControllerState::wait_for_plant);
  EXPECT_EQ(statuses[100].report.state, ControllerState::safe_hold);
  EXPECT_EQ(statuses.back().report.fault, FaultCode::heartbeat_timeout);
  EXPECT_TRUE(io_.commands().empty());
}

TEST_F(DigControllerAppTest, APlantStatusWithoutSensorsIsNotAPlantThatAppeared) {
  SensorTraffic status_only = SensorTraffic::silence();
  status_only.plant_status = PlantState::running;
  io_.set_default_traffic(status_only);
  app().start();
  run_through(kPlantWaitTicks);
  EXPECT_EQ(app().fault(), FaultCode::heartbeat_timeout);
  EXPECT_EQ(app().fault_tick(), 10'000U);
}

TEST_F(DigControllerAppTest, RejectedFramesAreCountedAndReportedButNotLatched) {
  io_.script_read(40, SensorTraffic::rejected_frame(FaultCode::bad_crc));
  SensorTraffic stale = SensorTraffic::rejected_frame(FaultCode::bad_counter);
  stale.lost = 2;
  io_.script_read(140, stale);
  app().start();
  run_through(40);
  EXPECT_EQ(app().state(), ControllerState::hold) << "one rejected frame is not a fault";
  EXPECT_EQ(app().fault(), FaultCode::none);
  EXPECT_EQ(app().reported_fault(), FaultCode::bad_crc);
  run_through(299);
  EXPECT_EQ(app().state(), ControllerState::dig);
  EXPECT_EQ(app().fault(), FaultCode::none);

  // Status ticks: 0 (hold), 100 (dig), 200: the rejection shows from the next heartbeat on.
  const auto& statuses = io_.statuses();
  ASSERT_EQ(status_ticks(), (std::vector<std::uint64_t>{0, 100, 200}));
  EXPECT_EQ(statuses[0].report.fault, FaultCode::none);
  EXPECT_EQ(statuses[0].report.rejected_frames, 0U);
  EXPECT_EQ(statuses[1].report.state, ControllerState::dig);
  EXPECT_EQ(statuses[1].report.fault, FaultCode::bad_crc);
  EXPECT_EQ(statuses[1].report.rejected_frames, 1U);
  EXPECT_EQ(statuses[2].report.fault, FaultCode::bad_counter);
  EXPECT_EQ(statuses[2].report.rejected_frames, 2U);
  EXPECT_EQ(statuses[2].report.lost_frames, 2U);
  EXPECT_EQ(command_ticks(), every_sample_tick(0, 290)) << "the dig goes on through both rejections";

  // A persistent corruption: its data counts as missing, so it ends in sensor_timeout at the
  // third on-schedule tick.
  io_.script_reads(300, 400, SensorTraffic::rejected_frame(FaultCode::bad_crc));
  run_through(301);
  EXPECT_EQ(app().state(), ControllerState::dig);
  run_tick();
  EXPECT_EQ(app().fault(), FaultCode::sensor_timeout);
  EXPECT_EQ(app().fault_tick(), 302U);
  EXPECT_EQ(app().status(0).rejected_frames, 5U);  // 1 + 1 + 3
}

TEST_F(DigControllerAppTest, SafeHoldIsLatchedAndCommandsStopForGood) {
  SensorTraffic bus_off = SensorTraffic::healthy();
  bus_off.bus_off = true;
  io_.script_read(37, bus_off);
  SensorTraffic out_of_range = SensorTraffic::healthy();
  out_of_range.complete_set = false;
  out_of_range.value_out_of_range = true;
  io_.script_read(50, out_of_range);  // a second fault after the first
  app().start();
  run_through(37);
  ASSERT_EQ(app().fault(), FaultCode::bus_off);
  // Healthy traffic again from tick 38: the controller stays in safe hold.
  run_through(1000);
  EXPECT_TRUE(app().finished());
  EXPECT_EQ(tick_, 338U) << "three heartbeats (300 ticks) after the fault at tick 37";
  for (std::size_t t = 37; t < states_.size(); ++t) {
    ASSERT_EQ(states_[t], ControllerState::safe_hold) << "tick " << t;
  }
  EXPECT_EQ(app().fault(), FaultCode::bus_off) << "the first fault is the one latched";
  EXPECT_EQ(app().fault_tick(), 37U);
  EXPECT_EQ(command_ticks(), (std::vector<std::uint64_t>{0, 10, 20, 30}));
  EXPECT_EQ(rig_->log().records().size(), 4U);
  // Safe hold at once at tick 37, then every 100 ticks until the app finishes.
  const std::vector<std::uint64_t> ticks = status_ticks();
  ASSERT_GE(ticks.size(), 4U);
  EXPECT_EQ(std::vector<std::uint64_t>(ticks.end() - 4, ticks.end()), (std::vector<std::uint64_t>{37, 137, 237, 337}));
  for (std::size_t i = ticks.size() - 4; i < ticks.size(); ++i) {
    EXPECT_EQ(io_.statuses()[i].report.state, ControllerState::safe_hold);
    EXPECT_EQ(io_.statuses()[i].report.fault, FaultCode::bus_off);
  }
}

}  // namespace
}  // namespace excavator::app
