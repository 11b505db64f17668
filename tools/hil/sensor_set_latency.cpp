#include "tools/hil/sensor_set_latency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace excavator::tools {

namespace {

// Nearest-rank quantile of sorted values (the LatencyHistogram's convention: the value at or
// below which the fraction q of the values lie).
double quantile(const std::vector<double>& sorted, double q) {
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[rank == 0 ? 0 : rank - 1];
}

}  // namespace

SensorSetLatency sensor_set_latency(std::span<const app::ControllerSampleRecord> commands,
                                    std::span<const plant::PlantStepRecord> plant) {
  constexpr std::int64_t kCounterCycle = 16;  // the E2E alive counter's 4 bits
  std::vector<double> latencies_us;
  latencies_us.reserve(commands.size());
  std::size_t scheduled_by_then = 0;  // plant records scheduled no later than the command
  for (const app::ControllerSampleRecord& c : commands) {
    while (scheduled_by_then < plant.size() && plant[scheduled_by_then].time_ns <= c.time_ns) ++scheduled_by_then;
    const std::int64_t wanted = ((c.source_tick % kCounterCycle) + kCounterCycle) % kCounterCycle;
    // The latest of the last 16 scheduled subintervals whose step is congruent to the reading's.
    for (std::size_t back = 0; back < static_cast<std::size_t>(kCounterCycle) && back < scheduled_by_then; ++back) {
      const plant::PlantStepRecord& p = plant[scheduled_by_then - 1 - back];
      if (static_cast<std::int64_t>(p.step % kCounterCycle) == wanted) {
        latencies_us.push_back(static_cast<double>(c.time_ns - p.time_ns) / 1e3);
        break;
      }
    }
  }
  SensorSetLatency result;
  result.commands = latencies_us.size();
  if (latencies_us.empty()) return result;
  std::sort(latencies_us.begin(), latencies_us.end());
  result.p50_us = quantile(latencies_us, 0.50);
  result.p99_us = quantile(latencies_us, 0.99);
  result.max_us = latencies_us.back();
  return result;
}

}  // namespace excavator::tools
