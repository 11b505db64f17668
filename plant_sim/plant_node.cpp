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

PlantNode::PlantNode(ExcavatorPlant& plant, PlantIo& io, PlantLog& log, hal::io::LoopClock& clock, PlantTicker& ticker,
                     const PlantNodeSettings& settings)
    : plant_(plant), io_(io), log_(log), clock_(clock), ticker_(ticker), settings_(settings) {
  plant_.lock();  // the valves are closed until the first command opens them
  if (settings_.status_period_subintervals < 1) settings_.status_period_subintervals = 1;
}

void PlantNode::lock(hal::io::FaultCode reason, std::int64_t now_ns) {
  if (state_ == hal::io::PlantState::locked) return;
  plant_.lock();
  state_ = hal::io::PlantState::locked;
  report_.lock_reason = reason;
  report_.lock_step = plant_.steps();
  report_.quiet_subintervals_at_lock = quiet_subintervals_;
  // In lockstep the loop's time may be an earlier reading (it reads the clock only where time
  // matters): a lock is such a place, and the exit after it is timed from here.
  report_.lock_ns = settings_.mode == PlantMode::lockstep ? clock_.now_ns() : now_ns;
  status_due_ = true;
}

void PlantNode::handle(const PlantInputs& in, std::int64_t now_ns) {
  report_.last_inputs = in;
  if (in.controller_status_seen && in.controller_state == hal::io::ControllerState::safe_hold) {
    // The controller stopped commanding on purpose: its fault is the reason the valves close
    // (a status without one, which no controller sends, counts as commands stopping).
    lock(in.controller_fault != hal::io::FaultCode::none ? in.controller_fault : hal::io::FaultCode::command_timeout,
         now_ns);
  }
  if (in.controller_status_seen && in.controller_state == hal::io::ControllerState::finished &&
      state_ != hal::io::PlantState::locked) {
    // The hand-over at the end of a dig: the valves close on the controller's word. The locked
    // status that confirms it goes out first, ahead of this pass's sensor sets, so the
    // controller has it with the first of them (in lockstep it reads no further).
    lock(hal::io::FaultCode::none, now_ns);
    handed_over_ = true;
    maybe_send_status(true);
  }
  if (in.command_received && state_ != hal::io::PlantState::locked) {
    plant_.set_command(in.command_N);
    if (state_ == hal::io::PlantState::boot) {
      plant_.unlock();
      state_ = hal::io::PlantState::running;
      status_due_ = true;
    }
    if (!ever_commanded_) first_command_step_ = plant_.steps();
    ever_commanded_ = true;
    report_.last_command_step = plant_.steps();
    report_.last_command_ns = now_ns;  // lockstep: -1 (not read) unless the clock was read for it
  }
}

void PlantNode::publish(std::int64_t now_ns, bool log_it) {
  hal::io::SensorReading reading = plant_.sensors();
  const SensorFaults& faults = settings_.sensor_faults;
  const std::uint64_t since_first_command = plant_.steps() - first_command_step_;
  if (ever_commanded_ && faults.frozen(since_first_command)) {
    if (!encoders_frozen_) frozen_theta_rad_ = reading.theta_rad;
    encoders_frozen_ = true;
    reading.theta_rad = frozen_theta_rad_;
  }
  if (!(ever_commanded_ && faults.silenced(since_first_command))) io_.send_sensors(reading, plant_.steps());
  if (log_it) log_.append(plant_, now_ns);
}

void PlantNode::maybe_send_status(bool force) {
  const std::uint64_t step = plant_.steps();
  if (force || status_due_ ||
      step - last_status_step_ >= static_cast<std::uint64_t>(settings_.status_period_subintervals)) {
    const PlantInputs& in = report_.last_inputs;
    io_.send_status({state_, report_.lock_reason == hal::io::FaultCode::none ? in.last_rejection : report_.lock_reason,
                     in.rejected_frames, in.lost_frames, report_.loop.subinterval_overruns});
    status_due_ = false;
    last_status_step_ = step;
  }
}

std::int64_t PlantNode::machine_time_ns() const {
  return static_cast<std::int64_t>(plant_.steps()) * settings_.subinterval_ns;
}

bool PlantNode::should_exit(std::int64_t now_ns) const {
  return state_ == hal::io::PlantState::locked && now_ns - report_.lock_ns >= settings_.exit_after_lock_ns;
}

PlantRunReport PlantNode::run(const volatile std::sig_atomic_t* stop) {
  const std::int64_t started_ns = clock_.now_ns();
  report_.exit = settings_.mode == PlantMode::realtime ? run_realtime(stop).exit : run_lockstep(stop).exit;
  report_.loop.wall_ns = clock_.now_ns() - started_ns;
  report_.loop.machine_ns = static_cast<std::int64_t>(report_.loop.ticks) * settings_.subinterval_ns;
  if (report_.exit == PlantExit::command_loss && report_.last_inputs.controller_status_seen &&
      (report_.last_inputs.controller_state == hal::io::ControllerState::done ||
       report_.last_inputs.controller_state == hal::io::ControllerState::finished)) {
    report_.exit = PlantExit::dig_complete;
  }
  // A stop request closes the valves before the process goes: a simulated machine left
  // running would still answer as if it were driven.
  if (report_.exit == PlantExit::stopped) lock(hal::io::FaultCode::stop_requested, clock_.now_ns());
  maybe_send_status(true);
  io_.flush();
  return report_;
}

// Both loops read the clock once per pass and make one receive and one send call per tick
// (or per lockstep burst: the sensor sets and the status frame go out together): where a system call is expensive (user-mode Linux: ~0.1 ms each)
// that is what keeps 1 kHz possible.
PlantRunReport PlantNode::run_realtime(const volatile std::sig_atomic_t* stop) {
  // Per subinterval: one timer wait, one receive and one send call, no clock read (the timer
  // says how late we are); the log's times are the subintervals' scheduled times.
  const std::int64_t dt = settings_.subinterval_ns;
  PlantInputs in;
  ticker_.start(dt);
  publish(ticker_.origin_ns() - dt, true);
  maybe_send_status(true);
  io_.flush();
  for (;;) {
    if (*stop != 0) return report_.exit = PlantExit::stopped, report_;
    if (plant_.steps() >= settings_.max_steps) return report_.exit = PlantExit::max_steps, report_;
    const std::uint64_t periods = ticker_.wait_next();
    if (periods > 1) report_.loop.subinterval_overruns += periods - 1;
    io_.drain(in);
    for (std::uint64_t p = 0; p < periods && plant_.steps() < settings_.max_steps; ++p) {
      const std::int64_t scheduled = ticker_.origin_ns() + static_cast<std::int64_t>(plant_.steps()) * dt;
      handle(in, scheduled);
      // Steps caught up back to back after a stall do not count towards the command
      // timeout: no time passed between them, so the controller (stalled by the same
      // hiccup) could not have sent anything.
      if (in.command_received) {
        quiet_subintervals_ = 0;
      } else if (p + 1 == periods) {
        ++quiet_subintervals_;
      }
      in.command_received = false;  // a command is applied once, at the first step after it
      if (state_ == hal::io::PlantState::running && quiet_subintervals_ >= settings_.command_timeout_subintervals) {
        lock(hal::io::FaultCode::command_timeout, scheduled);
      }
      plant_.step();
      publish(scheduled, true);
      ++report_.loop.ticks;
    }
    maybe_send_status(false);
    io_.flush();  // the subinterval's sensor frames and the status, if due: one bus call
    if (handed_over_) return report_.exit = PlantExit::dig_complete, report_;
    const std::int64_t now = ticker_.origin_ns() + static_cast<std::int64_t>(plant_.steps()) * dt;
    if (should_exit(now)) return report_.exit = PlantExit::command_loss, report_;
  }
}

PlantRunReport PlantNode::run_lockstep(const volatile std::sig_atomic_t* stop) {
  // The clock is read only where time matters: after a wait that timed out (a silence of
  // lockstep_command_timeout, which locks the valves) and while locked (the exit is timed).
  // An answered SYNC burst reads none: one system call less per sample period where system
  // calls are expensive (docs/PERFORMANCE.md). The log's time is the machine's,
  // steps x subinterval, as the bus log's in lockstep.
  PlantInputs in;
  std::int64_t now = clock_.now_ns();
  bool published_initial = false;
  maybe_send_status(true);
  io_.flush();
  for (;;) {
    if (*stop != 0) return report_.exit = PlantExit::stopped, report_;
    if (plant_.steps() >= settings_.max_steps) return report_.exit = PlantExit::max_steps, report_;
    const bool input = io_.wait_for_input(now + settings_.lockstep_command_timeout_ns, now);
    // A stop signal ends the wait early: that is no silence of the controller's.
    if (*stop != 0) return report_.exit = PlantExit::stopped, report_;
    const bool silence = !input;
    const bool clock_read = silence || state_ == hal::io::PlantState::locked;
    if (clock_read) now = clock_.now_ns();
    io_.drain(in);
    handle(in, clock_read ? now : -1);
    if (in.syncs_received > 0) {
      const std::uint64_t wanted = in.last_sync_tick;
      const std::uint64_t have = plant_.steps();
      if (wanted == 0 && have == 0) {
        // SYNC(0) asks for the initial state. Answered once: a repeated SYNC(0) (a controller
        // that started before us and asks again) finds its answer already queued.
        // The status goes first, so that the controller has it when the sensor set completes.
        if (!published_initial) {
          maybe_send_status(true);
          publish(machine_time_ns(), true);
          published_initial = true;
        } else {
          ++report_.duplicate_syncs;
        }
      } else if (wanted > have) {
        // A pipelined controller sends a sample period's SYNCs at once: several may be read
        // together, and are answered together. Ticks beyond those received were lost on the
        // way and are caught up.
        const std::uint64_t received = static_cast<std::uint64_t>(in.syncs_received);
        if (wanted - have > received) report_.skipped_syncs += wanted - have - received;
        while (plant_.steps() < wanted) {
          if (state_ == hal::io::PlantState::running &&
              plant_.steps() - report_.last_command_step >=
                  static_cast<std::uint64_t>(settings_.command_timeout_subintervals)) {
            lock(hal::io::FaultCode::command_timeout, now);
          }
          plant_.step();
          publish(machine_time_ns(), true);
        }
        report_.loop.ticks += wanted - have;
      } else {
        ++report_.duplicate_syncs;
      }
    }
    if (state_ != hal::io::PlantState::locked && silence &&
        (state_ == hal::io::PlantState::running || ever_commanded_)) {
      lock(hal::io::FaultCode::command_timeout, now);
    }
    maybe_send_status(false);
    io_.flush();  // the answer to a SYNC burst (its sensor sets, the status if due): one bus call
    if (handed_over_) return report_.exit = PlantExit::dig_complete, report_;
    if (should_exit(now)) return report_.exit = PlantExit::command_loss, report_;
  }
}

}  // namespace excavator::plant
