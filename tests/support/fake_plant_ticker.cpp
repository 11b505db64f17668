#include "tests/support/fake_plant_ticker.hpp"

namespace excavator::test_support {

void FakePlantTicker::start(std::int64_t period_ns) {
  period_ns_ = period_ns;
  origin_ns_ = clock_.peek_ns() + period_ns;
  boundaries_ = 0;
}

std::uint64_t FakePlantTicker::wait_next() {
  std::uint64_t periods = 1;
  if (const auto scripted = periods_.find(waits_); scripted != periods_.end() && scripted->second >= 1) {
    periods = scripted->second;
  }
  ++waits_;
  boundaries_ += periods;
  clock_.advance_to_ns(origin_ns_ + static_cast<std::int64_t>(boundaries_ - 1) * period_ns_);
  trace_.add(PortCall::ticker_wait_next, clock_.peek_ns(), periods);
  return periods;
}

}  // namespace excavator::test_support
