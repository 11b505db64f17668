#pragma once
/// The loop clock of the Linux processes: CLOCK_MONOTONIC, absolute-deadline sleeps with
/// clock_nanosleep(TIMER_ABSTIME) (no drift: each deadline is computed from the loop's origin,
/// never from the last wake-up), interrupted sleeps resumed.
#include <cstdint>

#include "hal/io/loop_clock.hpp"

namespace hal::os {

class MonotonicClock final : public hal::io::LoopClock {
 public:
  std::int64_t now_ns() override;
  void sleep_until(std::int64_t t_ns) override;
  void yield() override;
};

}  // namespace hal::os
