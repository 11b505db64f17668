#include "firmware/program/loop_statistics_json.hpp"

namespace excavator::program {

namespace {

void write_histogram(JsonWriter& json, const app::LatencyHistogram& histogram) {
  json.begin_object();
  json.key("p50").number(histogram.percentile(0.50));
  json.key("p99").number(histogram.percentile(0.99));
  json.key("max").number(histogram.max_us());
  json.end_object();
}

}  // namespace

void write_loop_statistics(JsonWriter& json, const app::LoopStatistics& stats) {
  json.begin_object();
  json.key("ticks").integer(stats.ticks);
  json.key("wakeup_latency_us");
  write_histogram(json, stats.wakeup_latency_us);
  json.key("compute_us");
  write_histogram(json, stats.compute_us);
  json.key("subinterval_overruns").integer(stats.subinterval_overruns);
  json.key("sample_deadline_misses").integer(stats.sample_deadline_misses);
  json.key("wall_s").number(static_cast<double>(stats.wall_ns) / 1e9);
  // 0 for a loop that took no measurable time (it did not run).
  json.key("realtime_factor")
      .number(stats.wall_ns > 0 ? static_cast<double>(stats.machine_ns) / static_cast<double>(stats.wall_ns) : 0.0);
  json.end_object();
}

}  // namespace excavator::program
