#pragma once
/// Inverts the cylinders' known first-order pressure lag on the force command (first_order_lag.hpp).
///
/// The controller cannot measure the cylinder forces (the bus has no pressure signals), so it
/// keeps its own model of them, fed with the commands it sent: F̂_{k+1} = β·F̂_k + (1 − β)·u_k.
/// To make the force reach the law's value w_k at the end of sample k it commands
///     u_k = (w_k − β·F̂_k) / (1 − β),
/// saturated at the cylinders' limits (the plant saturates too, so the model stays exact as long
/// as the lag is the one configured). Without lag (T = 0) u_k = w_k, the paper's command.
///
/// command_for(): O(1), no allocation, no OS call. The model starts at zero force, as the
/// plant's cylinders do before the first command.
#include "firmware/control/first_order_lag.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"

namespace excavator::control {

class LagCompensator {
 public:
  explicit LagCompensator(const HeldLag& lag) : beta_(lag_decay_per_sample(lag)) {}

  /// The command that brings the modelled force to `target_N` by the end of the sample,
  /// saturated at `limits`; the model advances with it. Returns the saturated cylinders' count.
  int command_for(const model::CylinderForces& target_N, const model::CylinderForceLimits& limits,
                  model::CylinderForces& command_N);

  /// The modelled cylinder forces at the start of the coming sample.
  [[nodiscard]] const model::CylinderForces& modelled_force_N() const { return force_N_; }
  [[nodiscard]] double decay_per_sample() const { return beta_; }

 private:
  double beta_;
  model::CylinderForces force_N_ = model::CylinderForces::Zero();
};

}  // namespace excavator::control
