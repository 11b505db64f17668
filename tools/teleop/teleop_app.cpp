#include "tools/teleop/teleop_app.hpp"

#include <cmath>

namespace excavator::teleop {

namespace {

// As the controller's plausibility check (dig_controller_app.cpp): a reading this far outside
// the joint box is a failed encoder, not a pose.
constexpr double kPlausibilityMargin_rad = 0.05;

bool outside(const model::JointLimits& box, const model::JointVector& theta_rad) {
  for (int i = 0; i < 3; ++i) {
    if (!(theta_rad(i) >= box.lower_rad(i) && theta_rad(i) <= box.upper_rad(i))) return true;
  }
  return false;
}

bool active(ControllerState state) {
  return state == ControllerState::hold || state == ControllerState::dig || state == ControllerState::done;
}

}  // namespace

TeleopApp::TeleopApp(control::OperatorAssist& assist, DeflectionSource& operator_input, TeleopLog& log,
                     const config::DigConfiguration& config)
    : assist_(assist),
      input_(operator_input),
      log_(log),
      per_sample_(config.timing.subintervals_per_sample()),
      sample_period_s_(config.timing.sample_period_s),
      hold_before_samples_(config.timing.hold_before_dig_samples),
      hold_after_samples_(config.timing.hold_after_dig_samples),
      sensor_timeout_ticks_(config.runtime.sensor_timeout_subintervals),
      plant_wait_ns_(static_cast<std::int64_t>(std::llround(config.runtime.plant_wait_timeout_s * 1e9))),
      status_period_ticks_(
          static_cast<std::uint64_t>(std::llround(config.runtime.status_period_s / config.timing.subinterval_s))),
      plausible_(config.nominal.joint_limits) {
  plausible_.lower_rad.array() -= kPlausibilityMargin_rad;
  plausible_.upper_rad.array() += kPlausibilityMargin_rad;
  if (status_period_ticks_ == 0) status_period_ticks_ = 1;
}

void TeleopApp::enter(ControllerState state) {
  if (state != state_) status_due_ = true;
  state_ = state;
}

void TeleopApp::latch(FaultCode fault, std::uint64_t tick) {
  if (fault_ == FaultCode::none) {
    fault_ = fault;
    fault_tick_ = tick;
  }
  enter(ControllerState::safe_hold);
}

app::ControllerStatusReport TeleopApp::status(std::uint64_t cycle_overruns) const {
  return {state_, fault_ != FaultCode::none ? fault_ : last_rejection_, rejected_, lost_, cycle_overruns};
}

TickActions TeleopApp::on_tick(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns,
                               bool catching_up) {
  TickActions actions;
  if (!started_clock_) {
    started_clock_ = true;
    start_ns_ = now_ns;
  }
  rejected_ = sensors.rejected_frames;
  lost_ = sensors.lost_frames;
  if (sensors.last_rejection != FaultCode::none) last_rejection_ = sensors.last_rejection;
  supervise(tick, sensors, now_ns, catching_up);
  if (active(state_) || (state_ == ControllerState::finished && !finished_)) command(tick, sensors, actions);
  if (state_ == ControllerState::safe_hold && tick - fault_tick_ >= 3 * status_period_ticks_) finished_ = true;
  if (status_due_ || tick - last_status_tick_ >= status_period_ticks_ || finished_) {
    actions.send_status = true;
    status_due_ = false;
    last_status_tick_ = tick;
  }
  return actions;
}

void TeleopApp::supervise(std::uint64_t tick, const SensorSnapshot& sensors, std::int64_t now_ns, bool catching_up) {
  if (stop_requested_ && !finished_) {
    latch(FaultCode::stop_requested, tick);
    finished_ = true;
    return;
  }
  if (state_ == ControllerState::wait_for_plant) {
    if (sensors.bus_off) {
      latch(FaultCode::bus_off, tick);
    } else if (sensors.complete && sensors.plant_status_seen && sensors.plant_state != hal::io::PlantState::locked) {
      origin_tick_ = tick;
      missing_ticks_ = 0;
      assist_.start_at(sensors.reading.theta_rad);  // the reference starts where the machine stands
      enter(ControllerState::hold);
    } else if (now_ns - start_ns_ >= plant_wait_ns_) {
      latch(FaultCode::heartbeat_timeout, tick);
    }
  } else if (active(state_)) {
    if (sensors.complete) {
      missing_ticks_ = 0;
    } else if (!catching_up) {
      ++missing_ticks_;
    }
    if (sensors.value_out_of_range || (sensors.complete && outside(plausible_, sensors.reading.theta_rad))) {
      latch(FaultCode::value_out_of_range, tick);
    } else if (sensors.bus_off) {
      latch(FaultCode::bus_off, tick);
    } else if (sensors.plant_status_seen && sensors.plant_state == hal::io::PlantState::locked) {
      latch(FaultCode::plant_locked, tick);
    } else if (missing_ticks_ >= sensor_timeout_ticks_) {
      latch(FaultCode::sensor_timeout, tick);
    }
  } else if (state_ == ControllerState::finished) {
    if (sensors.value_out_of_range) {
      latch(FaultCode::value_out_of_range, tick);
    } else if (sensors.bus_off) {
      latch(FaultCode::bus_off, tick);
    } else if (sensors.plant_status_seen && sensors.plant_state == hal::io::PlantState::locked) {
      handover_confirmed_ = true;
      finished_ = true;
    } else if (tick - handover_tick_ >= 3 * status_period_ticks_) {
      finished_ = true;  // unconfirmed: the plant's command timeout closes its valves
    }
  }
}

void TeleopApp::command(std::uint64_t tick, const SensorSnapshot& sensors, TickActions& actions) {
  const std::uint64_t task_tick = tick - origin_tick_;
  assist_.observe(sensors.reading, static_cast<std::int64_t>(task_tick));
  if (task_tick % static_cast<std::uint64_t>(per_sample_) != 0) return;
  const auto sample = static_cast<std::int64_t>(task_tick / static_cast<std::uint64_t>(per_sample_));
  const double teach_time_s = static_cast<double>(sample - hold_before_samples_) * sample_period_s_;
  model::JointVector deflection = model::JointVector::Zero();
  if (state_ == ControllerState::hold && sample >= hold_before_samples_) enter(ControllerState::dig);
  if (state_ == ControllerState::dig) {
    if (input_.ended_at(teach_time_s)) {
      enter(ControllerState::done);
    } else {
      deflection = input_.deflection_at(teach_time_s);
    }
  }
  const control::OperatorAssistOutput out = assist_.step(deflection);
  if (out.status != control::ControlStatus::ok) {
    latch(FaultCode::unreachable_target, tick);
    return;
  }
  actions.send_command = true;
  actions.sample_tick = true;
  actions.command_N = out.command_N;
  pending_.sample = sample;
  pending_.teach_time_s = teach_time_s;
  pending_.source_tick = sensors.reading.source_tick;
  pending_.state = state_;
  pending_.deflection = deflection;
  pending_.measured = assist_.measurement();
  pending_.output = out;
  pending_valid_ = state_ != ControllerState::finished;  // the hand-over's commands are not logged
  if (state_ == ControllerState::done && ++done_samples_ > hold_after_samples_) {
    enter(ControllerState::finished);
    handover_tick_ = tick;
  }
}

void TeleopApp::on_command_sent(std::int64_t /*now_ns*/) {
  if (!pending_valid_) return;
  log_.append(pending_);
  pending_valid_ = false;
}

}  // namespace excavator::teleop
