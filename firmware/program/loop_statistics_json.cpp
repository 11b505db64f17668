#include "firmware/program/loop_statistics_json.hpp"

#include "firmware/program/json_writer.hpp"

namespace excavator::program {

std::string loop_statistics_json(const app::LoopStatistics& s) {
  const auto histogram = [](const app::LatencyHistogram& h) {
    return "{\"p50\": " + json_number(h.percentile(0.50)) + ", \"p99\": " + json_number(h.percentile(0.99)) +
           ", \"max\": " + json_number(h.max_us()) + "}";
  };
  return "{\"ticks\": " + std::to_string(s.ticks) + ", \"wakeup_latency_us\": " + histogram(s.wakeup_latency_us) +
         ", \"compute_us\": " + histogram(s.compute_us) +
         ", \"subinterval_overruns\": " + std::to_string(s.subinterval_overruns) +
         ", \"sample_deadline_misses\": " + std::to_string(s.sample_deadline_misses) + "}";
}

}  // namespace excavator::program
