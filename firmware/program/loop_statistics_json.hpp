#pragma once
/// A node loop's statistics (firmware/app/loop_statistics.hpp) as the `loop` object of
/// controller.json, plant.json and summary.json. Off the control path (allocates).
#include <string>

#include "firmware/app/loop_statistics.hpp"

namespace excavator::program {

/// {"ticks": …, "wakeup_latency_us": {"p50","p99","max"}, "compute_us": {…},
///  "subinterval_overruns": …, "sample_deadline_misses": …}
std::string loop_statistics_json(const app::LoopStatistics& stats);

}  // namespace excavator::program
