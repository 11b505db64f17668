#include "firmware/control/gain_design.hpp"

#include <cmath>
#include <numbers>

namespace excavator::control {

const char* to_string(GainDesignStatus status) {
  switch (status) {
    case GainDesignStatus::ok: return "ok";
    case GainDesignStatus::overshoot_out_of_range:
      return "overshoot must lie strictly between 0 and 1 (a fraction: 0.10 for 10 %)";
    case GainDesignStatus::settling_time_not_positive: return "settling time must be positive";
  }
  return "unknown";
}

GainDesign design_pd_gains(const TransientSpec& spec) {
  GainDesign design;
  if (!(spec.overshoot_fraction > 0.0 && spec.overshoot_fraction < 1.0)) {
    design.status = GainDesignStatus::overshoot_out_of_range;
    return design;
  }
  if (!(spec.settling_time_s > 0.0) || !std::isfinite(spec.settling_time_s)) {
    design.status = GainDesignStatus::settling_time_not_positive;
    return design;
  }
  constexpr double kTwoPercentSettlingRule = 4.0;
  const double log_os = std::log(spec.overshoot_fraction);
  const double zeta = -log_os / std::sqrt(std::numbers::pi * std::numbers::pi + log_os * log_os);
  const double omega = kTwoPercentSettlingRule / (zeta * spec.settling_time_s);
  design.status = GainDesignStatus::ok;
  design.gains = {zeta, omega, omega * omega, 2.0 * zeta * omega};
  return design;
}

}  // namespace excavator::control
