#pragma once
/// A node loop's statistics (firmware/app/loop_statistics.hpp) as the `loop` object of
/// controller.json, plant.json and summary.json. Off the control path (allocates).
#include "firmware/app/loop_statistics.hpp"
#include "firmware/program/json_writer.hpp"

namespace excavator::program {

/// Writes the object {"ticks", "wakeup_latency_us": {"p50", "p99", "max"}, "compute_us": {…},
/// "subinterval_overruns", "sample_deadline_misses"} as the next value of `json` (inside an
/// object: after json.key("loop")). Counts are integers, durations in µs as json_number writes
/// them. Throws std::logic_error where `json` cannot take a value (JsonWriter's misuse rules).
void write_loop_statistics(JsonWriter& json, const app::LoopStatistics& stats);

}  // namespace excavator::program
