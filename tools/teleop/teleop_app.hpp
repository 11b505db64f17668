#pragma once
/// excavator-teleop's firmware behind the controller's loop (a LoopApplication of
/// firmware/app/loop_app.hpp): the operator assist (firmware/control/operator_assist.hpp) with the
/// controller's protocol, so the unchanged excavator-plant sees a controller (docs/RUNTIME.md,
/// docs/TEACH_AND_REPEAT.md):
///
///   boot → wait_for_plant → hold → dig → done → finished (hand-over)     fault → safe_hold
///
/// - wait_for_plant: until a complete sensor set and a plant status that is not `locked`
///   (heartbeat_timeout after runtime.plant_wait_timeout_s); the assist's reference starts at
///   that first measured pose.
/// - hold: timing.hold_before_dig_s with zero deflections; dig: the operator's deflections
///   until the source ends (the script's last row); done: timing.hold_after_dig_s with zero
///   deflections; finished: zero deflections until the plant answers `locked` (or three
///   heartbeats pass, unconfirmed), then the loop ends: the controller's hand-over.
/// - the controller's watchdog: runtime.sensor_timeout_subintervals on-schedule ticks without a
///   complete set → sensor_timeout; a value out of range, bus-off, the plant `locked` while
///   active, or an assist failure (unreachable_target) → safe_hold, latched, no more commands;
///   the loop ends three heartbeats later. A stop request latches stop_requested and ends at once.
///
/// Each control sample is logged (TeleopLog, caller's storage) up to the end of `done`.
/// on_tick(): O(1), no allocation, no OS call.
#include <cstdint>
#include <span>

#include "firmware/app/loop_app.hpp"
#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/operator_assist.hpp"
#include "tools/teleop/deflection_source.hpp"

namespace excavator::teleop {

using app::ControllerState;
using app::FaultCode;
using app::SensorSnapshot;
using app::TickActions;

struct TeleopSampleRecord {
  std::int64_t sample = 0;  ///< control sample from the start of the hold
  double teach_time_s = 0;  ///< time since the dig began (negative during the hold)
  std::int64_t source_tick = 0;
  ControllerState state = ControllerState::hold;
  model::JointVector deflection = model::JointVector::Zero();
  control::JointMeasurement measured;
  control::OperatorAssistOutput output;
};

/// The samples of one teach, in storage the caller allocated; a full log counts what it drops.
class TeleopLog {
 public:
  explicit TeleopLog(std::span<TeleopSampleRecord> storage) : storage_(storage) {}
  void append(const TeleopSampleRecord& record) {
    if (size_ < storage_.size()) {
      storage_[size_++] = record;
    } else {
      ++dropped_;
    }
  }
  [[nodiscard]] std::span<const TeleopSampleRecord> records() const { return storage_.first(size_); }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }

 private:
  std::span<TeleopSampleRecord> storage_;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

class TeleopApp {
 public:
  /// Keeps references to every argument; all must outlive the app.
  TeleopApp(control::OperatorAssist& assist, DeflectionSource& operator_input, TeleopLog& log,
            const config::DigConfiguration& config);
  // Not copyable or movable: the loop keeps a view of it (app::LoopApp::of).
  TeleopApp(const TeleopApp&) = delete;
  TeleopApp& operator=(const TeleopApp&) = delete;

  /// Leaves boot: waits for the plant.
  void start() { enter(ControllerState::wait_for_plant); }

  [[nodiscard]] ControllerState state() const { return state_; }
  [[nodiscard]] bool finished() const { return finished_; }
  void request_stop() { stop_requested_ = true; }
  [[nodiscard]] TickActions on_tick(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                                    bool catching_up);
  void on_command_sent(std::int64_t now_ns);
  [[nodiscard]] app::ControllerStatusReport status(std::uint64_t cycle_overruns) const;

  [[nodiscard]] FaultCode fault() const { return fault_; }
  /// True when the teach ended in `finished` and the plant confirmed it with `locked`.
  [[nodiscard]] bool handover_confirmed() const { return handover_confirmed_; }
  /// True when the teach ran to its hand-over (confirmed or not).
  [[nodiscard]] bool completed() const { return state_ == ControllerState::finished && finished_; }
  [[nodiscard]] std::uint64_t fault_tick() const { return fault_tick_; }

 private:
  void enter(ControllerState state);
  void latch(FaultCode fault, std::uint64_t tick);
  void supervise(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns, bool catching_up);
  void command(std::uint64_t tick, const SensorSnapshot& sensors, TickActions& actions);

  control::OperatorAssist& assist_;
  DeflectionSource& input_;
  TeleopLog& log_;
  int per_sample_;
  double sample_period_s_;
  std::int64_t hold_before_samples_;
  int hold_after_samples_;
  int sensor_timeout_ticks_;
  std::int64_t plant_wait_ns_;
  std::uint64_t status_period_ticks_;
  model::JointLimits plausible_;
  ControllerState state_ = ControllerState::boot;
  FaultCode fault_ = FaultCode::none;
  FaultCode last_rejection_ = FaultCode::none;
  bool started_clock_ = false;
  std::int64_t start_ns_ = 0;
  std::uint64_t origin_tick_ = 0;
  std::uint64_t fault_tick_ = 0;
  std::uint64_t handover_tick_ = 0;
  std::uint64_t last_status_tick_ = 0;
  bool status_due_ = true;
  int missing_ticks_ = 0;
  int done_samples_ = 0;
  bool finished_ = false;
  bool handover_confirmed_ = false;
  bool stop_requested_ = false;
  std::uint32_t rejected_ = 0;
  std::uint32_t lost_ = 0;
  TeleopSampleRecord pending_;
  bool pending_valid_ = false;
};

}  // namespace excavator::teleop
