#pragma once
/// A PlantTicker for tests on the fake clock: start() puts the first period boundary one
/// period after the clock's time, each wait_next() moves the clock to the next boundary and
/// reports one period, or as many as the script says for that wait ("wait 10 returns 4": a
/// stall of three extra periods, which the plant then catches up).
///
/// Test code: allocates as it records.
#include <cstdint>
#include <map>

#include "hal/io/plant_ticker.hpp"
#include "tests/support/fake_loop_clock.hpp"
#include "tests/support/port_trace.hpp"

namespace excavator::test_support {

class FakePlantTicker final : public hal::io::PlantTicker {
 public:
  FakePlantTicker(FakeLoopClock& clock, PortTrace& trace) : clock_(clock), trace_(trace) {}

  void start(std::int64_t period_ns) override;
  std::uint64_t wait_next() override;
  std::int64_t origin_ns() const override { return origin_ns_; }

  /// Wait number `wait_index` (0 = the first) reports `periods` boundaries (≥ 1).
  void script_periods(std::uint64_t wait_index, std::uint64_t periods) { periods_[wait_index] = periods; }
  std::uint64_t waits() const { return waits_; }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  FakeLoopClock& clock_;
  PortTrace& trace_;
  std::map<std::uint64_t, std::uint64_t> periods_;
  std::int64_t period_ns_ = 0;
  std::int64_t origin_ns_ = 0;
  std::uint64_t boundaries_ = 0;
  std::uint64_t waits_ = 0;
};

}  // namespace excavator::test_support
