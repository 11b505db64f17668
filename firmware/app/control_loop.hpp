#pragma once
/// The controller's loop: paces DigControllerApp ticks and moves its actions through the HAL.
///
/// Real time: tick k starts at t0 + k·subinterval on the loop clock (absolute deadlines, so
/// no drift accumulates). A tick that starts late is run at once and counted; the next ones
/// follow back to back until the loop is on schedule again (caught up, never skipped), with a
/// yield in between so that peers delayed by the same hiccup can deliver their frames.
/// Lockstep: after each sample's command the loop asks for the next sample period at once,
/// SYNC(k+1)..SYNC(k+N) in the same bus call as the command, then runs tick k+1..k+N as the
/// plant's sensor sets arrive (the burst waits at most runtime.lockstep_reply_timeout_s; a
/// missing answer counts as missing sensors): deterministic, one round trip per sample, and
/// no clock read per sample: the clock is read after a wait that brought nothing (the plant's
/// silence), in safe hold and, for the statistics, on one sample in 16 (three reads). The
/// commands' log time is the machine's: plant subinterval x subinterval.
///
/// No allocation and no OS call of its own: everything goes through LoopClock and ControllerIo.
#include <csignal>
#include <cstdint>

#include "firmware/app/dig_controller_app.hpp"
#include "firmware/app/loop_app.hpp"
#include "firmware/app/loop_statistics.hpp"
#include "hal/io/controller_io.hpp"
#include "hal/io/loop_clock.hpp"

namespace excavator::app {

using hal::io::LoopClock;
using hal::io::SensorSetStatus;

enum class LoopMode { realtime, lockstep };

struct LoopSettings {
  LoopMode mode = LoopMode::realtime;
  std::int64_t subinterval_ns = 0;
  int subintervals_per_sample = 0;
  std::int64_t lockstep_reply_timeout_ns = 0;
  /// Hard stop for the loop, in ticks (a safety net against a peer that never ends the dig).
  std::uint64_t max_ticks = 0;
};

/// Runs until app.finished() or max_ticks; returns the number of ticks run. `stop` (a flag a
/// signal handler sets, or null) is read at the start of every tick: once it is non-zero the
/// app is asked to stop (DigControllerApp::request_stop), which ends the loop at that tick.
[[nodiscard]] std::uint64_t run_control_loop(const LoopSettings& settings, LoopClock& clock, ControllerIo& io,
                                             DigControllerApp& app, LoopStatistics& stats,
                                             const volatile std::sig_atomic_t* stop = nullptr);

/// The same loop for any application seen through LoopApp (the automatic dig above runs
/// through LoopApp::of(app), unchanged; excavator-teleop's operator assist through its own).
[[nodiscard]] std::uint64_t run_control_loop(const LoopSettings& settings, LoopClock& clock, ControllerIo& io,
                                             const LoopApp& app, LoopStatistics& stats,
                                             const volatile std::sig_atomic_t* stop = nullptr);

}  // namespace excavator::app
