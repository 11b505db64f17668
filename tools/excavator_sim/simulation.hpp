#pragma once
/// One digging stroke in one process: the firmware's DigTask drives the simulated plant
/// directly, sensor readings every subinterval, a command every sample, exactly the data flow
/// the bus carries later. This is the reference the HIL runs are compared against.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/program/stroke_plan.hpp"  // SetupError
#include "tools/common/dig_record.hpp"

namespace excavator::tools {

struct SimulationRun {
  std::vector<SampleRecord> rows;  ///< one per control sample, k = 0..N−1
  DigSummary summary;
  std::uint64_t saturated_commands = 0;  ///< samples where a cylinder command hit its limit
  std::uint64_t end_stop_hits = 0;       ///< plant subintervals with a joint on an end stop
  std::uint64_t fault_samples = 0;       ///< samples whose control status was not ok
  std::uint64_t unencodable_frames = 0;  ///< readings or commands the DBC could not carry
};

/// Runs the whole stroke of `scenario`. Throws SetupError when the plan cannot be built.
/// `count_allocations`: when the allocation counter is linked in, the loop's allocations
/// are counted into summary.heap_allocations_in_loop.
SimulationRun run_simulation(const config::DigConfiguration& config, config::Scenario scenario);

}  // namespace excavator::tools
