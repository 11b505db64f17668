#pragma once
/// The controller's loop: paces DigControllerApp ticks and moves its actions through the HAL.
///
/// Real time: tick k starts at t0 + k·subinterval on the loop clock (absolute deadlines, so
/// no drift accumulates). A tick that starts late is run at once and counted; the next ones
/// follow back to back until the loop is on schedule again (caught up, never skipped), with a
/// yield in between so that peers delayed by the same hiccup can deliver their frames.
/// Lockstep: tick k sends SYNC(k), waits for the plant's sensor frames of subinterval k (at
/// most runtime.lockstep_reply_timeout_s; a missing answer counts as missing sensors), runs
/// the tick and sends the command before SYNC(k+1): deterministic, as fast as the bus allows.
///
/// No allocation and no OS call of its own: everything goes through LoopClock and ControllerIo.
#include <cstdint>

#include "firmware/app/dig_controller_app.hpp"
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

/// Runs until app.finished() or max_ticks; returns the number of ticks run.
[[nodiscard]] std::uint64_t run_control_loop(const LoopSettings& settings, LoopClock& clock, ControllerIo& io,
                                             DigControllerApp& app, LoopStatistics& stats);

}  // namespace excavator::app
