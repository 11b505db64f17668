#include "hal/os/periodic_timer.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <sys/timerfd.h>
#include <unistd.h>

#include "hal/os/monotonic_clock.hpp"

namespace hal::os {

namespace {
constexpr std::int64_t kNsPerS = 1'000'000'000;
timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}
}  // namespace

PeriodicTimer::PeriodicTimer() : fd_(timerfd_create(CLOCK_MONOTONIC, TFD_CLOEXEC)) {
  if (fd_ < 0) throw std::runtime_error(std::string("timerfd_create failed: ") + std::strerror(errno));
}

PeriodicTimer::~PeriodicTimer() {
  if (fd_ >= 0) close(fd_);
}

void PeriodicTimer::start(std::int64_t period_ns) {
  MonotonicClock clock;
  origin_ns_ = clock.now_ns() + period_ns;
  itimerspec spec{};
  spec.it_value = to_timespec(origin_ns_);
  spec.it_interval = to_timespec(period_ns);
  timerfd_settime(fd_, TFD_TIMER_ABSTIME, &spec, nullptr);
}

std::uint64_t PeriodicTimer::wait_next() {
  std::uint64_t expirations = 0;
  for (;;) {
    const ssize_t n = read(fd_, &expirations, sizeof expirations);
    if (n == static_cast<ssize_t>(sizeof expirations)) return expirations;
    // A signal (a stop request) interrupts the wait: report one period so that the caller
    // runs its loop once and sees its stop flag.
    if (n < 0 && errno == EINTR) return 1;
  }
}

}  // namespace hal::os
