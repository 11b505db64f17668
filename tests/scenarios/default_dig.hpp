#pragma once
/// The digging strokes the system tests look at: the default configuration (config/default.toml,
/// the reference hypothetical excavator), one of the paper's scenarios, and the controller's full or
/// reduced (C ≡ 0) model, switched exactly as `excavator-sim --reduced-model` switches it.
#include <gtest/gtest.h>
#include <ostream>
#include <string>
#include <vector>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/model/dynamics.hpp"

namespace excavator::scenario_tests {

struct DigCase {
  config::Scenario scenario = config::Scenario::homogeneous;
  model::CoriolisModel controller_model = model::CoriolisModel::full;
};

/// "homogeneous_full", "bilayered_reduced", …: readable GoogleTest parameter names.
std::string case_name(const DigCase& dig_case);

/// How GoogleTest prints a case in its messages (instead of the struct's bytes).
inline void PrintTo(const DigCase& dig_case, std::ostream* out) { *out << case_name(dig_case); }

/// For INSTANTIATE_TEST_SUITE_P's name argument.
struct DigCaseName {
  std::string operator()(const ::testing::TestParamInfo<DigCase>& info) const { return case_name(info.param); }
};

/// The strokes the paper tabulates: both soils, each with the full and the reduced model.
std::vector<DigCase> paper_cases();

/// Those and free motion (no soil), with both models.
std::vector<DigCase> every_case();

/// The built-in defaults, loaded once (as every program loads them without --config).
const config::DigConfiguration& default_configuration();

/// The defaults with the controller's model chosen as --reduced-model chooses it.
config::DigConfiguration configuration_for(model::CoriolisModel controller_model);

}  // namespace excavator::scenario_tests
