#include "firmware/app/dig_controller_app.hpp"

#include <cmath>

namespace excavator::app {

namespace {

// A reading this far outside the joint box cannot be a real pose: the end stops are at the
// limits, so only a failed encoder reports it.
constexpr double kPlausibilityMargin_rad = 0.05;

std::uint64_t whole_ticks(double seconds, double subinterval_s) {
  return static_cast<std::uint64_t>(std::llround(seconds / subinterval_s));
}

bool outside(const model::JointLimits& box, const model::JointVector& theta_rad) {
  for (int i = 0; i < 3; ++i) {
    if (!(theta_rad(i) >= box.lower_rad(i) && theta_rad(i) <= box.upper_rad(i))) return true;
  }
  return false;
}

}  // namespace

DigControllerApp::DigControllerApp(control::DigTask& task, ControllerLog& log, const config::TimingConfig& timing,
                                   const config::RuntimeConfig& runtime, const model::JointLimits& joint_limits)
    : task_(task),
      log_(log),
      per_sample_(timing.subintervals_per_sample()),
      sensor_timeout_ticks_(runtime.sensor_timeout_subintervals),
      following_error_limit_rad_(runtime.following_error_limit_rad),
      sensor_blackout_ticks_(static_cast<std::uint64_t>(runtime.sensor_blackout_subintervals)),
      hold_after_samples_(timing.hold_after_dig_samples),
      plant_wait_ns_(static_cast<std::int64_t>(std::llround(runtime.plant_wait_timeout_s * 1e9))),
      status_period_ticks_(whole_ticks(runtime.status_period_s, timing.subinterval_s)),
      plausible_(joint_limits) {
  plausible_.lower_rad.array() -= kPlausibilityMargin_rad;
  plausible_.upper_rad.array() += kPlausibilityMargin_rad;
  if (status_period_ticks_ == 0) status_period_ticks_ = 1;
}

void DigControllerApp::start() { enter(ControllerState::wait_for_plant); }

void DigControllerApp::enter(ControllerState state) {
  if (state != state_) status_due_ = true;
  state_ = state;
}

void DigControllerApp::latch(FaultCode fault, std::uint64_t tick) {
  if (fault_ == FaultCode::none) {
    fault_ = fault;
    fault_tick_ = tick;
    fault_catch_up_ticks_ = catch_up_ticks_while_missing_;
    last_complete_tick_before_fault_ = last_complete_tick_;
  }
  enter(ControllerState::safe_hold);
}

ControllerStatusReport DigControllerApp::status(std::uint64_t cycle_overruns) const {
  return {state_, reported_fault(), rejected_, lost_, cycle_overruns};
}

TickActions DigControllerApp::on_tick(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                                      bool catching_up) {
  TickActions actions;
  if (!started_clock_) {
    started_clock_ = true;
    start_ns_ = now_ns;
  }
  rejected_ = sensors.rejected_frames;
  lost_ = sensors.lost_frames;
  if (sensors.last_rejection != FaultCode::none) last_rejection_ = sensors.last_rejection;
  if (sensors.complete) last_complete_tick_ = tick;

  supervise(tick, sensors, now_ns, catching_up);
  if (state_ == ControllerState::hold || state_ == ControllerState::dig || state_ == ControllerState::done ||
      (state_ == ControllerState::finished && !finished_)) {
    command(tick, sensors, now_ns, sensors.complete && !catching_up, actions);
  }
  if (state_ == ControllerState::safe_hold && tick - fault_tick_ >= 3 * status_period_ticks_) {
    finished_ = true;  // the fault has been on the bus for three heartbeats
  }
  if (status_due_ || tick - last_status_tick_ >= status_period_ticks_ || finished_) {
    actions.send_status = true;
    status_due_ = false;
    last_status_tick_ = tick;
  }
  return actions;
}

void DigControllerApp::supervise(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                                 bool catching_up) {
  if (stop_requested_ && !finished_) {
    latch(FaultCode::stop_requested, tick);  // no-op for the fault if one was latched before
    finished_ = true;                        // the status goes out with this tick
  } else if (state_ == ControllerState::finished) {
    supervise_handover(tick, sensors);
  } else if (state_ == ControllerState::wait_for_plant) {
    if (sensors.bus_off) {
      latch(FaultCode::bus_off, tick);
    } else if (sensors.complete && sensors.plant_status_seen && sensors.plant_state != PlantState::locked) {
      origin_tick_ = tick;
      missing_ticks_ = 0;
      enter(ControllerState::hold);
    } else if (now_ns - start_ns_ >= plant_wait_ns_) {
      latch(FaultCode::heartbeat_timeout, tick);
    }
  } else if (state_ == ControllerState::hold || state_ == ControllerState::dig || state_ == ControllerState::done) {
    supervise_dig(tick, sensors, catching_up);
  }
}

void DigControllerApp::supervise_dig(std::uint64_t tick, const SensorSnapshot& sensors, bool catching_up) {
  if (sensors.complete) {
    missing_ticks_ = 0;
    catch_up_ticks_while_missing_ = 0;
  } else if (!catching_up) {
    ++missing_ticks_;
  } else {
    ++catch_up_ticks_while_missing_;
  }
  if (sensors.value_out_of_range || (sensors.complete && outside(plausible_, sensors.reading.theta_rad))) {
    latch(FaultCode::value_out_of_range, tick);
  } else if (sensors.bus_off) {
    latch(FaultCode::bus_off, tick);
  } else if (sensors.plant_status_seen && sensors.plant_state == PlantState::locked) {
    latch(FaultCode::plant_locked, tick);
  } else if (missing_ticks_ >= sensor_timeout_ticks_ ||
             static_cast<std::uint64_t>(missing_ticks_) + catch_up_ticks_while_missing_ >= sensor_blackout_ticks_) {
    latch(FaultCode::sensor_timeout, tick);
  }
}

void DigControllerApp::supervise_handover(std::uint64_t tick, const SensorSnapshot& sensors) {
  if (sensors.value_out_of_range) {
    latch(FaultCode::value_out_of_range, tick);
  } else if (sensors.bus_off) {
    latch(FaultCode::bus_off, tick);
  } else if (sensors.plant_status_seen && sensors.plant_state == PlantState::locked) {
    handover_confirmed_ = true;
    finished_ = true;
  } else if (tick - handover_tick_ >= 3 * status_period_ticks_) {
    finished_ = true;  // unconfirmed: the plant's command timeout closes its valves
  }
}

void DigControllerApp::command(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                               bool fresh_reading, TickActions& actions) {
  control::ControlOutput out;
  if (!task_.on_subinterval(tick - origin_tick_, sensors.reading, out)) return;
  if (out.status != control::ControlStatus::ok) {
    latch(FaultCode::unreachable_target, tick);
    return;
  }
  // The encoders against the plan: a reading that no longer follows it (frozen, jammed) is
  // refused before its command goes out. Only a reading of this tick counts: after a stall of
  // the host the loop catches up its samples on the last reading, which the plan has left
  // behind without the machine having done anything wrong (the sensor watchdog covers that).
  if (fresh_reading &&
      (sensors.reading.theta_rad - task_.last_desired_theta_rad()).cwiseAbs().maxCoeff() > following_error_limit_rad_) {
    latch(FaultCode::following_error, tick);
    return;
  }
  actions.send_command = true;
  actions.sample_tick = true;
  actions.command_N = out.command_N;
  pending_.task_sample = task_.last_sample();
  pending_.plan_sample = task_.last_plan_sample();
  pending_.tick = tick - origin_tick_;
  pending_.source_tick = sensors.reading.source_tick;
  pending_.time_ns = now_ns;
  pending_.measured = task_.last_measurement();
  pending_.output = out;
  // The hand-over's commands hold the end pose; they are not samples of the dig.
  pending_valid_ = state_ != ControllerState::finished;
  if (state_ == ControllerState::finished) return;  // holding the end pose until the plant locks
  if (task_.finished()) {
    if (state_ == ControllerState::done) ++done_samples_;
    enter(ControllerState::done);
  } else {
    enter(task_.holding() ? ControllerState::hold : ControllerState::dig);
  }
  pending_.state = state_;
  if (state_ == ControllerState::done && done_samples_ >= hold_after_samples_) {
    enter(ControllerState::finished);
    handover_tick_ = tick;
  }
}

void DigControllerApp::on_command_sent(std::int64_t now_ns) {
  if (!pending_valid_) return;
  pending_.time_ns = now_ns;
  log_.append(pending_);
  pending_valid_ = false;
}

}  // namespace excavator::app
