#include "hal/os/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>
#include <sched.h>

namespace hal::os {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
}

std::int64_t MonotonicClock::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void MonotonicClock::sleep_until(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerS);
  // A signal (e.g. SIGTERM asking us to stop) interrupts the sleep; the caller checks its
  // stop flag at the next tick, so resuming the same absolute deadline is always right.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void MonotonicClock::yield() { sched_yield(); }

}  // namespace hal::os
