#pragma once
/// A LoopClock for tests: time stands still unless something moves it, so every time a loop
/// sees is known in advance.
///
/// - sleep_until(t) moves the clock to t (at once if t has passed), plus the lateness the
///   script gives that sleep: "the wake-up of sleep 20 comes 3.5 ms late" is how a test makes
///   tick 20 of the real-time loop start late (the loop sleeps once per tick).
/// - now_ns() may move time on by a fixed step after each read (set_advance_per_read_ns), for
///   code that polls the clock against a deadline (ControllerLink, PlantLink).
/// - yield() is counted and moves time on by yield_cost_ns (0 by default).
/// - The test, or a scripted port standing for a slow peer, moves it with advance_ns().
/// Time never goes back. Every sleep and yield is recorded in the PortTrace, if one is given.
///
/// Test code: allocates as it records.
#include <cstdint>
#include <map>
#include <vector>

#include "hal/io/loop_clock.hpp"
#include "tests/support/port_trace.hpp"

namespace excavator::test_support {

class FakeLoopClock final : public hal::io::LoopClock {
 public:
  explicit FakeLoopClock(std::int64_t start_ns, PortTrace* trace = nullptr) : now_ns_(start_ns), trace_(trace) {}

  std::int64_t now_ns() override;
  void sleep_until(std::int64_t t_ns) override;
  void yield() override;

  // --- the script -------------------------------------------------------------------------
  /// Sleep number `sleep_index` (0 = the first sleep_until call) wakes `late_ns` after its
  /// target (or after now, when the target has already passed).
  void script_late_wakeup(std::uint64_t sleep_index, std::int64_t late_ns) { late_wakeups_[sleep_index] = late_ns; }
  void set_advance_per_read_ns(std::int64_t step_ns) { advance_per_read_ns_ = step_ns; }
  void set_yield_cost_ns(std::int64_t cost_ns) { yield_cost_ns_ = cost_ns; }
  /// Moves time on (a negative step is ignored: time never goes back).
  void advance_ns(std::int64_t step_ns);
  /// Moves time to `t_ns` if that lies ahead; otherwise leaves it.
  void advance_to_ns(std::int64_t t_ns);

  // --- what happened ----------------------------------------------------------------------
  /// The time, without the side effects of now_ns() (no read counted, no step).
  std::int64_t peek_ns() const { return now_ns_; }
  std::uint64_t reads() const { return reads_; }
  std::uint64_t yields() const { return yields_; }
  /// Every sleep_until() argument, in order.
  const std::vector<std::int64_t>& sleep_targets() const { return sleep_targets_; }
  /// Where each sleep left the clock.
  const std::vector<std::int64_t>& wake_times() const { return wake_times_; }

 private:
  std::int64_t now_ns_;
  PortTrace* trace_;
  std::map<std::uint64_t, std::int64_t> late_wakeups_;
  std::int64_t advance_per_read_ns_ = 0;
  std::int64_t yield_cost_ns_ = 0;
  std::uint64_t reads_ = 0;
  std::uint64_t yields_ = 0;
  std::vector<std::int64_t> sleep_targets_;
  std::vector<std::int64_t> wake_times_;
};

}  // namespace excavator::test_support
