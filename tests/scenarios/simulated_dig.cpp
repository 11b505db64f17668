#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {

tools::SimulationRun run_default_dig(const DigCase& dig_case) {
  return tools::run_simulation(configuration_for(dig_case.controller_model), dig_case.scenario);
}

}  // namespace excavator::scenario_tests
