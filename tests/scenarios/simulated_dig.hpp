#pragma once
/// A default stroke run through run_simulation, the code behind excavator-sim.
#include "tests/scenarios/default_dig.hpp"
#include "tools/excavator_sim/simulation.hpp"

namespace excavator::scenario_tests {

/// One whole stroke of `dig_case` with the default configuration.
tools::SimulationRun run_default_dig(const DigCase& dig_case);

}  // namespace excavator::scenario_tests
