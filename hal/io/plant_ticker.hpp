#pragma once
/// The plant's real-time pacing: a periodic timer (timerfd on Linux, hal/os/periodic_timer)
/// that says how many periods have elapsed, so that one system call both waits and tells how
/// late the plant is.
#include <cstdint>

namespace hal::io {

class PlantTicker {
 public:
  virtual ~PlantTicker() = default;
  /// Starts the period now; the first wait_next() returns one period later.
  virtual void start(std::int64_t period_ns) = 0;
  /// Blocks until the next period boundary; returns how many boundaries passed since the last
  /// return (1 on schedule, more after a stall: the missed subintervals are then caught up).
  virtual std::uint64_t wait_next() = 0;
  /// The monotonic time of the first boundary (for the log's timestamps).
  virtual std::int64_t origin_ns() const = 0;
};

}  // namespace hal::io
