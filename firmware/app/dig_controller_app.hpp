#pragma once
/// The controller firmware's behaviour, one subinterval at a time: the state machine, the
/// watchdog and the fault reactions around the DigTask. It sees only a SensorSnapshot per tick
/// and answers with what to send; pacing and I/O belong to the loop (control_loop.hpp), so the
/// same logic runs in real time, in lockstep and in unit tests.
///
/// Reactions (docs/RUNTIME.md):
/// - no complete sensor set for `sensor_timeout_subintervals` consecutive on-schedule ticks →
///   sensor_timeout. Ticks the loop runs back to back to catch up after a stall do not count:
///   no time passes between them, so the plant (stalled by the same hiccup) cannot have sent
///   anything; they neither advance nor reset the count. They do count towards the wider bound
///   `sensor_blackout_subintervals` (all ticks without a complete set, late or not), so that a
///   host that runs late on every tick still times out.
/// - at a sample, a joint reading of that tick (a complete set, on schedule) more than
///   `following_error_limit_rad` from the angle it should track → following_error (a frozen
///   encoder passes every end-to-end check);
/// - a value out of range, bus-off, the plant reporting `locked` while active, or a control
///   law failure → that fault;
///   every one of them: safe_hold (latched), no more commands (the plant's valves lock).
/// - frames rejected for a bad CRC or counter are counted and reported, not latched: their data
///   is treated as missing, so a persistent corruption ends in sensor_timeout.
/// - the plant not appearing within `plant_wait_timeout_s` → heartbeat_timeout. Measured on
///   the loop clock (on_tick's `now_ns`), not in ticks: a lockstep tick waiting for an absent
///   plant lasts a whole reply timeout.
///
/// The end of a dig is a hand-over, never a sudden stop: after the plan (dig) and the hold of
/// its end pose (done), the controller reports `finished` and keeps commanding the end pose
/// until the plant answers `locked` (its load-holding valves closed), then ends. The plant's
/// lock is the expected answer here, not a fault, and missing sensor frames no longer matter
/// (a plant that locked may stop). Should the answer not come within three heartbeats, the
/// controller ends anyway, unconfirmed: the plant's command timeout then closes its valves.
/// Only the samples up to the end of `done` are logged; the hand-over's commands are not.
///
/// on_tick(): O(1), no allocation, no OS call.
#include <cstdint>

#include "firmware/app/controller_log.hpp"
#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/dig_task.hpp"
#include "hal/io/controller_io.hpp"

namespace excavator::app {

using hal::io::ControllerIo;
using hal::io::ControllerState;
using hal::io::ControllerStatusReport;
using hal::io::FaultCode;
using hal::io::PlantState;
using hal::io::SensorSnapshot;

/// What one tick asks the loop to do.
struct TickActions {
  bool send_command = false;
  model::CylinderForces command_N = model::CylinderForces::Zero();
  bool send_status = false;
  /// True on a sample tick whose command was sent (the deadline bookkeeping needs it).
  bool sample_tick = false;
};

class DigControllerApp {
 public:
  /// Keeps references to `task` and `log`; both must outlive the app.
  DigControllerApp(control::DigTask& task, ControllerLog& log, const config::TimingConfig& timing,
                   const config::RuntimeConfig& runtime, const model::JointLimits& joint_limits);

  /// Leaves boot: the firmware is initialised and now waits for the plant.
  void start();

  /// Runs tick `tick` (consecutive, counted from start()) with this tick's snapshot. `now_ns`
  /// (the loop clock) is recorded in the log and times the wait for the plant. `catching_up`:
  /// the loop runs this tick late, right after the previous one (see the watchdog rule above).
  [[nodiscard]] TickActions on_tick(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                                    bool catching_up = false);

  /// Called by the loop once the command of a sample tick is on the bus.
  void on_command_sent(std::int64_t now_ns);

  /// An orderly stop (SIGTERM, SIGINT): the next on_tick() latches stop_requested (safe_hold:
  /// no more commands, so the plant locks at once on the status), sends that status and
  /// finishes in the same tick, in whatever state the dig was. Idempotent.
  void request_stop() { stop_requested_ = true; }

  [[nodiscard]] ControllerState state() const { return state_; }
  [[nodiscard]] FaultCode fault() const { return fault_; }
  /// The reported fault: the latched one, else the latest frame rejection reason.
  [[nodiscard]] FaultCode reported_fault() const { return fault_ != FaultCode::none ? fault_ : last_rejection_; }
  /// True when the loop should end: the dig was handed over (see above), or safe hold has been
  /// reported for long enough to be seen on the bus.
  [[nodiscard]] bool finished() const { return finished_; }
  /// True when the dig ended in `finished`: every sample commanded, the end pose held.
  [[nodiscard]] bool completed() const { return state_ == ControllerState::finished && finished_; }
  /// True when the plant confirmed the hand-over with `locked` (false after the three-heartbeat
  /// bound, or before the end).
  [[nodiscard]] bool handover_confirmed() const { return handover_confirmed_; }
  /// Tick at which `finished` began (valid once it did).
  [[nodiscard]] std::uint64_t handover_tick() const { return handover_tick_; }
  /// Tick at which the fault was latched (valid when fault() != none).
  [[nodiscard]] std::uint64_t fault_tick() const { return fault_tick_; }
  /// Catch-up ticks among those between the last complete sensor set and the fault.
  [[nodiscard]] std::uint64_t fault_catch_up_ticks() const { return fault_catch_up_ticks_; }
  /// The last tick with a complete sensor set (valid once one arrived). Sets keep arriving
  /// after a fault (the plant sends until it locks): see last_complete_tick_before_fault().
  [[nodiscard]] std::uint64_t last_complete_tick() const { return last_complete_tick_; }
  /// The last tick with a complete sensor set before the fault was latched (valid when
  /// fault() != none): fault_tick() minus this is how long the watchdog went without one.
  [[nodiscard]] std::uint64_t last_complete_tick_before_fault() const { return last_complete_tick_before_fault_; }
  /// Tick at which the hold (task tick 0) began.
  [[nodiscard]] std::uint64_t hold_start_tick() const { return origin_tick_; }
  [[nodiscard]] ControllerStatusReport status(std::uint64_t cycle_overruns) const;

 private:
  void latch(FaultCode fault, std::uint64_t tick);
  /// The state machine's transitions and the fault checks of this tick, before the law runs.
  void supervise(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns, bool catching_up);
  void supervise_dig(std::uint64_t tick, const SensorSnapshot& sensors, bool catching_up);
  void supervise_handover(std::uint64_t tick, const SensorSnapshot& sensors);
  /// Runs the DigTask; on a sample tick fills the command and the pending log record.
  /// `fresh_reading`: this tick's snapshot brought a complete set and the tick runs on schedule.
  void command(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns, bool fresh_reading,
               TickActions& actions);
  void enter(ControllerState state);

  control::DigTask& task_;
  ControllerLog& log_;
  int per_sample_;
  int sensor_timeout_ticks_;
  double following_error_limit_rad_;
  std::uint64_t sensor_blackout_ticks_;
  int hold_after_samples_;
  std::int64_t plant_wait_ns_;
  std::uint64_t status_period_ticks_;
  model::JointLimits plausible_;
  ControllerState state_ = ControllerState::boot;
  FaultCode fault_ = FaultCode::none;
  FaultCode last_rejection_ = FaultCode::none;
  std::int64_t start_ns_ = 0;  // the loop clock at the first tick
  bool started_clock_ = false;
  std::uint64_t origin_tick_ = 0;
  std::uint64_t fault_tick_ = 0;
  std::uint64_t last_complete_tick_ = 0;
  std::uint64_t last_complete_tick_before_fault_ = 0;
  std::uint64_t last_status_tick_ = 0;
  bool status_due_ = true;
  int missing_ticks_ = 0;
  std::uint64_t catch_up_ticks_while_missing_ = 0;
  std::uint64_t fault_catch_up_ticks_ = 0;
  int done_samples_ = 0;
  bool finished_ = false;
  std::uint64_t handover_tick_ = 0;
  bool handover_confirmed_ = false;
  bool stop_requested_ = false;
  std::uint32_t rejected_ = 0;
  std::uint32_t lost_ = 0;
  ControllerSampleRecord pending_;
  bool pending_valid_ = false;
};

}  // namespace excavator::app
