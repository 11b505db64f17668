#include "tests/support/fake_loop_clock.hpp"

namespace excavator::test_support {

std::int64_t FakeLoopClock::now_ns() {
  ++reads_;
  const std::int64_t now = now_ns_;
  advance_ns(advance_per_read_ns_);
  return now;
}

void FakeLoopClock::sleep_until(std::int64_t t_ns) {
  const auto index = static_cast<std::uint64_t>(sleep_targets_.size());
  sleep_targets_.push_back(t_ns);
  if (trace_ != nullptr) trace_->add(PortCall::sleep_until, now_ns_, static_cast<std::uint64_t>(t_ns));
  advance_to_ns(t_ns);
  if (const auto late = late_wakeups_.find(index); late != late_wakeups_.end()) advance_ns(late->second);
  wake_times_.push_back(now_ns_);
}

void FakeLoopClock::yield() {
  ++yields_;
  if (trace_ != nullptr) trace_->add(PortCall::yield, now_ns_);
  advance_ns(yield_cost_ns_);
}

void FakeLoopClock::advance_ns(std::int64_t step_ns) {
  if (step_ns > 0) now_ns_ += step_ns;
}

void FakeLoopClock::advance_to_ns(std::int64_t t_ns) {
  if (t_ns > now_ns_) now_ns_ = t_ns;
}

}  // namespace excavator::test_support
