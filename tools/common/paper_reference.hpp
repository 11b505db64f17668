#pragma once
/// The paper's published results: ‖e_i‖₂/N for θ2, θ3, θ4 over N = 200 samples
/// (Andrade-Cetto & Koivo, "Simulations"). These are reference data to compare against, not
/// parameters of the controller.
#include <array>
#include <optional>

#include "firmware/config/dig_configuration.hpp"

namespace excavator::tools {

using ErrorNorms = std::array<double, 3>;

inline std::optional<ErrorNorms> paper_error_norm_over_n_rad(config::Scenario scenario) {
  switch (scenario) {
    case config::Scenario::homogeneous: return ErrorNorms{1.0825e-4, 6.2551e-4, 7.5729e-5};
    case config::Scenario::bilayered: return ErrorNorms{6.8592e-5, 5.9203e-4, 7.2126e-5};
    case config::Scenario::free: return std::nullopt;  // the paper publishes no table for free motion
  }
  return std::nullopt;
}

}  // namespace excavator::tools
