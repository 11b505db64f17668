#pragma once
/// A fixed-size histogram of durations for the loop statistics: percentiles without storing
/// samples and without heap. Resolution 1 µs up to 1 ms, 100 µs up to 100 ms; anything longer
/// lands in an overflow bucket (the exact maximum is kept apart), so p50/p99 are exact to the
/// bucket width and `max` is exact.
///
/// record(): O(1). percentile(): O(buckets). No allocation, no OS call.
#include <array>
#include <cstdint>

namespace excavator::app {

class LatencyHistogram {
 public:
  void record(double duration_us);
  /// The smallest bucket upper edge below which `fraction` (0..1] of the records lie, in µs;
  /// 0 when empty. In the overflow bucket the exact maximum is returned.
  [[nodiscard]] double percentile(double fraction) const;
  [[nodiscard]] double max_us() const { return max_us_; }
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  static constexpr int kFineBuckets = 1000;   // [0, 1000) µs by 1 µs
  static constexpr int kCoarseBuckets = 990;  // [1 ms, 100 ms) by 100 µs
  static constexpr double kFineWidth_us = 1.0;
  static constexpr double kCoarseWidth_us = 100.0;
  static constexpr double kFineEnd_us = kFineBuckets * kFineWidth_us;
  std::array<std::uint32_t, kFineBuckets + kCoarseBuckets + 1> buckets_{};
  std::uint64_t count_ = 0;
  double max_us_ = 0.0;
};

}  // namespace excavator::app
