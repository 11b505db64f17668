#include "firmware/app/latency_histogram.hpp"

#include <cmath>

namespace excavator::app {

void LatencyHistogram::record(double duration_us) {
  // A clock that steps backwards cannot give a negative duration here; it counts as 0.
  const double d = duration_us > 0.0 ? duration_us : 0.0;
  std::size_t index = 0;
  if (d < kFineEnd_us) {
    index = static_cast<std::size_t>(d / kFineWidth_us);
  } else {
    const auto coarse = static_cast<std::size_t>((d - kFineEnd_us) / kCoarseWidth_us);
    index = kFineBuckets + (coarse < kCoarseBuckets ? coarse : kCoarseBuckets);
  }
  if (buckets_[index] < UINT32_MAX) ++buckets_[index];
  ++count_;
  if (d > max_us_) max_us_ = d;
}

double LatencyHistogram::percentile(double fraction) const {
  if (count_ == 0) return 0.0;
  const auto wanted = static_cast<std::uint64_t>(std::ceil(fraction * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < buckets_.size(); ++i) {
    seen += buckets_[i];
    if (seen >= wanted && seen > 0) {
      if (i + 1 == buckets_.size()) return max_us_;
      const double upper = i < kFineBuckets ? static_cast<double>(i + 1) * kFineWidth_us
                                            : kFineEnd_us + static_cast<double>(i - kFineBuckets + 1) * kCoarseWidth_us;
      // The bucket edge can exceed the largest value recorded; never report more than max.
      return upper < max_us_ ? upper : max_us_;
    }
  }
  return max_us_;
}

}  // namespace excavator::app
