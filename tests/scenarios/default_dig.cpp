#include "tests/scenarios/default_dig.hpp"

#include <optional>

#include "firmware/config/config_file.hpp"

namespace excavator::scenario_tests {

std::string case_name(const DigCase& dig_case) {
  return std::string(config::to_string(dig_case.scenario)) +
         (dig_case.controller_model == model::CoriolisModel::full ? "_full" : "_reduced");
}

std::vector<DigCase> paper_cases() {
  return {{config::Scenario::homogeneous, model::CoriolisModel::full},
          {config::Scenario::homogeneous, model::CoriolisModel::neglected},
          {config::Scenario::bilayered, model::CoriolisModel::full},
          {config::Scenario::bilayered, model::CoriolisModel::neglected}};
}

std::vector<DigCase> every_case() {
  std::vector<DigCase> cases = paper_cases();
  cases.push_back({config::Scenario::free, model::CoriolisModel::full});
  cases.push_back({config::Scenario::free, model::CoriolisModel::neglected});
  return cases;
}

const config::DigConfiguration& default_configuration() {
  static const config::DigConfiguration defaults = config::load_dig_configuration(std::nullopt);
  return defaults;
}

config::DigConfiguration configuration_for(model::CoriolisModel controller_model) {
  config::DigConfiguration c = default_configuration();
  // tools/excavator_sim/main.cpp: --reduced-model sets this flag; config::controller_settings
  // turns it into CoriolisModel::neglected for the controller (the plant keeps its full model).
  c.controller.reduced_model = controller_model == model::CoriolisModel::neglected;
  return c;
}

}  // namespace excavator::scenario_tests
