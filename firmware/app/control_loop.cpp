#include "firmware/app/control_loop.hpp"

namespace excavator::app {

namespace {

constexpr double kNsPerUs = 1000.0;

void send_actions(const TickActions& actions, ControllerIo& io, const LoopApp& app, std::uint64_t overruns) {
  if (actions.send_command) io.send_command(actions.command_N);
  if (actions.send_status) io.send_status(app.status(overruns));
}

bool stop_asked(const volatile std::sig_atomic_t* stop) { return stop != nullptr && *stop != 0; }

std::uint64_t run_realtime(const LoopSettings& s, LoopClock& clock, ControllerIo& io, const LoopApp& app,
                           LoopStatistics& stats, const volatile std::sig_atomic_t* stop) {
  const std::int64_t sample_ns = s.subinterval_ns * s.subintervals_per_sample;
  std::int64_t origin_ns = clock.now_ns() + s.subinterval_ns;
  SensorSnapshot sensors;
  std::uint64_t tick = 0;
  for (; tick < s.max_ticks && !app.finished(); ++tick) {
    if (stop_asked(stop)) app.request_stop();
    const bool was_waiting = app.state() == ControllerState::wait_for_plant;
    const std::int64_t scheduled_ns = origin_ns + static_cast<std::int64_t>(tick) * s.subinterval_ns;
    clock.sleep_until(scheduled_ns);
    const std::int64_t start_ns = clock.now_ns();
    const std::int64_t late_ns = start_ns - scheduled_ns;
    const bool catching_up = late_ns > s.subinterval_ns;
    if (catching_up) {
      ++stats.subinterval_overruns;
      clock.yield();
    }
    io.read_sensors(sensors);
    const TickActions actions = app.on_tick(tick, sensors, start_ns, catching_up);
    send_actions(actions, io, app, stats.subinterval_overruns);
    io.flush();  // the command goes out now, not at the next read
    stats.wakeup_latency_us.record(static_cast<double>(late_ns) / kNsPerUs);
    std::int64_t end_ns = start_ns;
    if (actions.sample_tick) {
      // The clock is read again only where it tells something (a clock read is a system
      // call on some targets): compute time and the deadline of the ticks that run the law.
      end_ns = clock.now_ns();
      app.on_command_sent(end_ns);
      // The sample this command belongs to began at the tick's scheduled start.
      if (end_ns - scheduled_ns > sample_ns) ++stats.sample_deadline_misses;
      stats.compute_us.record(static_cast<double>(end_ns - start_ns) / kNsPerUs);
    }
    ++stats.ticks;
    if (was_waiting && app.state() != ControllerState::wait_for_plant) {
      // The schedule of the stroke starts when the plant appears: whatever the start-up
      // phase fell behind (a plant starting up on the same CPU) is not the dig's backlog.
      origin_ns = end_ns - static_cast<std::int64_t>(tick) * s.subinterval_ns;
    }
  }
  return tick;
}

// The lockstep loop reads the clock where wall time matters, not once per sample (a clock
// read is a system call on some targets, 40-100 us inside user-mode Linux): after a wait that
// ended without the set (the plant's silence: the reply timeout, and the heartbeat timeout of
// a plant that does not appear), in safe hold, and on one sample in kStatisticsEvery for the
// loop statistics: at that sample's boundary and at the next one (the wall time of one
// sample period, wakeup_latency_us) and after its control step (compute_us). Between reads
// `now_ns` is the last reading: a wait's budget (deadline - now) is still the whole reply
// timeout for the first wait after a request, so the supervision of the plant's silence is
// unchanged. The log's time is the machine's (controller_log.hpp).
constexpr std::uint64_t kStatisticsEvery = 16;

std::uint64_t run_lockstep(const LoopSettings& s, LoopClock& clock, ControllerIo& io, const LoopApp& app,
                           LoopStatistics& stats, const volatile std::sig_atomic_t* stop) {
  const auto per_sample = static_cast<std::uint32_t>(s.subintervals_per_sample);
  SensorSnapshot sensors;
  std::uint64_t tick = 0;             // loop ticks, including those spent waiting for the plant
  std::uint32_t plant_tick = 0;       // the plant subinterval whose sensors come next
  std::uint32_t requested_up_to = 0;  // highest SYNC tick sent
  std::uint64_t sample_boundaries = 0;
  std::int64_t now_ns = clock.now_ns();
  std::int64_t requested_ns = now_ns;
  std::int64_t previous_sample_ns = -1;
  bool asked_initial = false;
  for (; tick < s.max_ticks && !app.finished(); ++tick) {
    // A stop request ends the loop at this tick: no more SYNC, no wait for the plant.
    const bool stopping = stop_asked(stop);
    if (stopping) app.request_stop();
    const ControllerState state = app.state();
    const bool active = !stopping && (state == ControllerState::hold || state == ControllerState::dig ||
                                      state == ControllerState::done || state == ControllerState::finished);
    const bool waiting = !stopping && state == ControllerState::wait_for_plant;
    if (waiting) {
      // SYNC(0) asks for the initial state, again after each reply timeout until the plant
      // answers (it may start after us).
      if (!asked_initial || now_ns - requested_ns >= s.lockstep_reply_timeout_ns) {
        requested_ns = now_ns;
        io.send_syncs(0, 0);
        asked_initial = true;
      }
    } else if (active && plant_tick > requested_up_to) {
      // The command for the sample just computed is queued: ask for the whole next sample
      // period with it, in one bus call. The plant answers each SYNC in order, so the readings
      // stay those of consecutive subintervals; one round trip per sample remains.
      requested_ns = now_ns;
      const std::uint32_t last = plant_tick - plant_tick % per_sample + per_sample;
      io.send_syncs(requested_up_to + 1, last);
      requested_up_to = last;
    }
    bool plant_moved_on = false;
    if (active || waiting) {
      // The whole burst has one deadline, counted from when it was asked for.
      const SensorSetStatus set =
          io.read_next_sensor_set(sensors, requested_ns + s.lockstep_reply_timeout_ns, now_ns, plant_tick);
      // A skipped set (one of its frames rejected) still means the plant produced that
      // subinterval: the next tick reads the next one, so both sides stay in step.
      plant_moved_on = set != SensorSetStatus::timeout;
      if (set == SensorSetStatus::timeout) now_ns = clock.now_ns();
    } else {
      io.read_sensors(sensors);
    }
    // Statistics on one sample in kStatisticsEvery: the clock at its boundary (when its
    // sensors are in) and at the next boundary is that sample period's wall time (the command
    // and SYNC burst out, the plant's answer, the control step), the lockstep "wake-up latency".
    bool timed_sample = false;
    if (plant_tick % per_sample == 0) {
      const std::uint64_t phase = sample_boundaries++ % kStatisticsEvery;
      if (phase <= 1) {
        now_ns = clock.now_ns();
        if (phase == 1 && plant_moved_on && previous_sample_ns >= 0) {
          stats.wakeup_latency_us.record(static_cast<double>(now_ns - previous_sample_ns) / kNsPerUs);
        }
        timed_sample = phase == 0 && plant_moved_on;
        previous_sample_ns = timed_sample ? now_ns : -1;
      }
    }
    const TickActions actions = app.on_tick(tick, sensors, now_ns, false);
    send_actions(actions, io, app, 0);
    if (actions.sample_tick) {
      if (timed_sample) {
        const std::int64_t end_ns = clock.now_ns();
        stats.compute_us.record(static_cast<double>(end_ns - now_ns) / kNsPerUs);
      }
      // The machine's time of the sensor set this command answers, as the plant logs it.
      app.on_command_sent(static_cast<std::int64_t>(plant_tick) * s.subinterval_ns);
    }
    ++stats.ticks;
    const ControllerState after = app.state();
    const bool now_active = after == ControllerState::hold || after == ControllerState::dig ||
                            after == ControllerState::done || after == ControllerState::finished;
    if (now_active && plant_moved_on) ++plant_tick;
    if (after == ControllerState::safe_hold) {
      io.flush();  // the fault's status frame goes out before the pause
      now_ns = clock.now_ns();
      clock.sleep_until(now_ns + s.subinterval_ns);
    }
  }
  io.flush();  // the last status frame
  return tick;
}

}  // namespace

std::uint64_t run_control_loop(const LoopSettings& settings, LoopClock& clock, ControllerIo& io, DigControllerApp& app,
                               LoopStatistics& stats, const volatile std::sig_atomic_t* stop) {
  return run_control_loop(settings, clock, io, LoopApp::of(app), stats, stop);
}

std::uint64_t run_control_loop(const LoopSettings& settings, LoopClock& clock, ControllerIo& io, const LoopApp& app,
                               LoopStatistics& stats, const volatile std::sig_atomic_t* stop) {
  const std::int64_t started_ns = clock.now_ns();
  const std::uint64_t ticks = settings.mode == LoopMode::realtime ? run_realtime(settings, clock, io, app, stats, stop)
                                                                  : run_lockstep(settings, clock, io, app, stats, stop);
  stats.wall_ns = clock.now_ns() - started_ns;
  stats.machine_ns = static_cast<std::int64_t>(ticks) * settings.subinterval_ns;
  return ticks;
}

}  // namespace excavator::app
