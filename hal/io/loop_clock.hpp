#pragma once
/// The clock a node's loop is paced by: CLOCK_MONOTONIC on Linux (hal/os/monotonic_clock), a
/// fake in tests, the plant's SYNC in lockstep. Nodes read time only through this port, so the
/// same loop runs in real time, in lockstep and under test.
#include <cstdint>

namespace hal::io {

class LoopClock {
 public:
  virtual ~LoopClock() = default;
  /// Monotonic time, ns. Never goes back.
  virtual std::int64_t now_ns() = 0;
  /// Sleeps until the absolute time `t_ns` (returns at once when it has passed).
  virtual void sleep_until(std::int64_t t_ns) = 0;
  /// Lets other runnable processes go first (used between caught-up ticks, so that a peer
  /// that was delayed by the same hiccup can deliver its frames).
  virtual void yield() = 0;
};

}  // namespace hal::io
