#pragma once
/// The plant's real-time pacing on Linux: a timerfd on CLOCK_MONOTONIC with absolute,
/// drift-free period boundaries. One read(2) both waits and returns how many boundaries have
/// passed, which keeps the per-subinterval system calls to a minimum (see PlantTicker).
#include <cstdint>

#include "hal/io/plant_ticker.hpp"

namespace hal::os {

class PeriodicTimer final : public hal::io::PlantTicker {
 public:
  PeriodicTimer();
  ~PeriodicTimer() override;
  PeriodicTimer(const PeriodicTimer&) = delete;
  PeriodicTimer& operator=(const PeriodicTimer&) = delete;

  void start(std::int64_t period_ns) override;
  std::uint64_t wait_next() override;
  std::int64_t origin_ns() const override { return origin_ns_; }

 private:
  int fd_ = -1;
  std::int64_t origin_ns_ = 0;
};

}  // namespace hal::os
