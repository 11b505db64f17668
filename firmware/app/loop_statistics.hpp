#pragma once
/// Per-cycle statistics of the controller's loop, reported in summary.json's `loop` object.
///
/// Real-time mode: wake-up latency = actual start of a tick − its scheduled start; compute =
/// start of the tick → end of its work; a subinterval overrun is a tick that started more than
/// one subinterval late (it is then run at once: late ticks are caught up, never skipped); a
/// sample deadline miss is a control output sent later than one sample period after its
/// sample's scheduled start.
/// Lockstep mode: there is no schedule; wake-up latency is the wall time of a sample period
/// (SYNC burst, the plant's answer, the control step), compute time is measured on every 16th
/// sample, and overruns and deadline misses are 0 by definition.
/// Both modes: the loop's wall-clock time on its clock, from its start to its end, and the
/// machine time it covered (ticks × subinterval); their ratio is its speed against real time
/// (about 1 in real time, the lockstep speed-up in lockstep).
#include <cstdint>

#include "firmware/app/latency_histogram.hpp"

namespace excavator::app {

struct LoopStatistics {
  std::uint64_t ticks = 0;
  LatencyHistogram wakeup_latency_us;
  LatencyHistogram compute_us;
  std::uint64_t subinterval_overruns = 0;
  std::uint64_t sample_deadline_misses = 0;
  std::int64_t wall_ns = 0;
  std::int64_t machine_ns = 0;
};

}  // namespace excavator::app
