#include "plant_sim/plant_node.hpp"

namespace excavator::plant {

namespace {
constexpr double kNsPerUs = 1000.0;
}

const char* to_string(PlantExit exit) {
  switch (exit) {
    case PlantExit::dig_complete: return "dig_complete";
    case PlantExit::command_loss: return "command_loss";
    case PlantExit::max_steps: return "max_steps";
    case PlantExit::stopped: return "stopped";
  }
  return "unknown";
}

PlantNode::PlantNode(ExcavatorPlant& plant, PlantIo& io, PlantLog& log, app::LoopClock& clock,
                     const PlantNodeSettings& settings)
    : plant_(plant), io_(io), log_(log), clock_(clock), settings_(settings) {
  plant_.lock();  // the valves are closed until the first command opens them
  if (settings_.status_period_subintervals < 1) settings_.status_period_subintervals = 1;
}

void PlantNode::lock(app::FaultCode reason, std::int64_t now_ns) {
  if (state_ == app::PlantState::locked) return;
  plant_.lock();
  state_ = app::PlantState::locked;
  report_.lock_reason = reason;
  report_.lock_step = plant_.steps();
  report_.lock_ns = now_ns;
  status_due_ = true;
}

void PlantNode::handle(const PlantInputs& in, std::int64_t now_ns) {
  report_.last_inputs = in;
  if (in.controller_status_seen && in.controller_state == app::ControllerState::safe_hold) {
    lock(app::FaultCode::command_timeout, now_ns);
  }
  if (in.command_received && state_ != app::PlantState::locked) {
    plant_.set_command(in.command_N);
    if (state_ == app::PlantState::boot) {
      plant_.unlock();
      state_ = app::PlantState::running;
      status_due_ = true;
    }
    ever_commanded_ = true;
    report_.last_command_step = plant_.steps();
    report_.last_command_ns = now_ns;
  }
}

void PlantNode::publish(std::int64_t now_ns, bool log_it) {
  io_.send_sensors(plant_.sensors());
  if (log_it) log_.append(plant_, now_ns);
}

void PlantNode::maybe_send_status(bool force) {
  const std::uint64_t step = plant_.steps();
  if (force || status_due_ || step - last_status_step_ >= static_cast<std::uint64_t>(settings_.status_period_subintervals)) {
    const PlantInputs& in = report_.last_inputs;
    io_.send_status({state_, report_.lock_reason == app::FaultCode::none ? in.last_rejection : report_.lock_reason,
                     in.rejected_frames, in.lost_frames, report_.loop.subinterval_overruns});
    status_due_ = false;
    last_status_step_ = step;
  }
}

bool PlantNode::should_exit(std::int64_t now_ns) const {
  return state_ == app::PlantState::locked && now_ns - report_.lock_ns >= settings_.exit_after_lock_ns;
}

PlantRunReport PlantNode::run(const volatile std::sig_atomic_t* stop) {
  report_.exit = settings_.mode == PlantMode::realtime ? run_realtime(stop).exit : run_lockstep(stop).exit;
  if (report_.exit == PlantExit::command_loss && report_.last_inputs.controller_status_seen &&
      report_.last_inputs.controller_state == app::ControllerState::done) {
    report_.exit = PlantExit::dig_complete;
  }
  maybe_send_status(true);
  return report_;
}

PlantRunReport PlantNode::run_realtime(const volatile std::sig_atomic_t* stop) {
  const std::int64_t dt = settings_.subinterval_ns;
  PlantInputs in;
  std::int64_t now = clock_.now_ns();
  publish(now, true);
  maybe_send_status(true);
  const std::int64_t origin = now + dt;
  for (std::uint64_t k = 0;; ++k) {
    if (*stop != 0) return report_.exit = PlantExit::stopped, report_;
    if (plant_.steps() >= settings_.max_steps) return report_.exit = PlantExit::max_steps, report_;
    const std::int64_t scheduled = origin + static_cast<std::int64_t>(k) * dt;
    clock_.sleep_until(scheduled);
    const std::int64_t start = clock_.now_ns();
    if (start - scheduled > dt) {
      ++report_.loop.subinterval_overruns;
      clock_.yield();
    }
    io_.drain(in);
    handle(in, start);
    if (state_ == app::PlantState::running &&
        plant_.steps() - report_.last_command_step >= static_cast<std::uint64_t>(settings_.command_timeout_subintervals)) {
      lock(app::FaultCode::command_timeout, start);
    }
    plant_.step();
    publish(clock_.now_ns(), true);
    maybe_send_status(false);
    const std::int64_t end = clock_.now_ns();
    report_.loop.wakeup_latency_us.record(static_cast<double>(start - scheduled) / kNsPerUs);
    report_.loop.compute_us.record(static_cast<double>(end - start) / kNsPerUs);
    ++report_.loop.ticks;
    if (should_exit(end)) return report_.exit = PlantExit::command_loss, report_;
  }
}

PlantRunReport PlantNode::run_lockstep(const volatile std::sig_atomic_t* stop) {
  PlantInputs in;
  std::int64_t last_input_ns = clock_.now_ns();
  bool published_initial = false;
  maybe_send_status(true);
  for (;;) {
    if (*stop != 0) return report_.exit = PlantExit::stopped, report_;
    if (plant_.steps() >= settings_.max_steps) return report_.exit = PlantExit::max_steps, report_;
    const std::int64_t waited_from = clock_.now_ns();
    const bool got = io_.wait_for_input(waited_from + settings_.lockstep_command_timeout_ns);
    const std::int64_t now = clock_.now_ns();
    io_.drain(in);
    if (got) last_input_ns = now;
    handle(in, now);
    if (in.syncs_received > 0) {
      const std::uint64_t wanted = in.last_sync_tick;
      const std::uint64_t have = plant_.steps();
      if (wanted == 0 && have == 0) {
        // SYNC(0) asks for the initial state; answered as often as asked, until the first step.
        // The status goes first, so that the controller has it when the sensor set completes.
        maybe_send_status(true);
        publish(clock_.now_ns(), !published_initial);
        published_initial = true;
      } else if (wanted > have) {
        // A pipelined controller sends a sample period's SYNCs at once: several may be read
        // together. Ticks beyond those received were lost on the way and are caught up.
        const std::uint64_t received = static_cast<std::uint64_t>(in.syncs_received);
        if (wanted - have > received) report_.skipped_syncs += wanted - have - received;
        while (plant_.steps() < wanted) {
          if (state_ == app::PlantState::running &&
              plant_.steps() - report_.last_command_step >=
                  static_cast<std::uint64_t>(settings_.command_timeout_subintervals)) {
            lock(app::FaultCode::command_timeout, now);
          }
          plant_.step();
          publish(clock_.now_ns(), true);
        }
        ++report_.loop.ticks;
        report_.loop.compute_us.record(static_cast<double>(clock_.now_ns() - now) / kNsPerUs);
      } else {
        ++report_.duplicate_syncs;
      }
    }
    if (state_ != app::PlantState::locked && now - last_input_ns >= settings_.lockstep_command_timeout_ns &&
        (state_ == app::PlantState::running || ever_commanded_)) {
      lock(app::FaultCode::command_timeout, now);
    }
    maybe_send_status(false);
    if (should_exit(clock_.now_ns())) return report_.exit = PlantExit::command_loss, report_;
  }
}

}  // namespace excavator::plant
