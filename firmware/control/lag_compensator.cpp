#include "firmware/control/lag_compensator.hpp"

namespace excavator::control {

int LagCompensator::command_for(const model::CylinderForces& target_N, const model::CylinderForceLimits& limits,
                                model::CylinderForces& command_N) {
  command_N = (target_N - beta_ * force_N_) / (1.0 - beta_);
  const int saturated = model::saturate_cylinder_forces(limits, command_N);
  force_N_ = beta_ * force_N_ + (1.0 - beta_) * command_N;
  return saturated;
}

}  // namespace excavator::control
