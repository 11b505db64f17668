#pragma once
/// Joint rates, and the acceleration the model misses, from the encoder readings alone: a
/// per-joint extended-state observer (a Luenberger observer on θ̈ = a + d, d' = 0) run at the
/// subinterval rate (0.001 s), where `a` is the acceleration the robust law asked for and `d`
/// the rest (mass and soil errors, the force sensor's noise, the lag's mismatch).
///
/// Why not the paper's backward difference: one encoder count q over one subinterval reads as a
/// rate of q/0.001 s (0.096 rad/s at 2⁻¹⁶ rev), which the rate gain turns into a commanded
/// acceleration of several rad/s² (docs/ROBUSTNESS.md). The observer predicts the motion from
/// the commanded acceleration and corrects it with every reading; its three poles, all at
/// z = e^(−ω·h) for the configured bandwidth ω, set how much a count moves the estimates.
///
/// Current-estimator form, per reading y after n subintervals:
///     x̄ = Φⁿ·x̂ + (prediction of a over the n subintervals),   x̂ = x̄ + L·(y − θ̄)
/// with x = [θ, θ̇, d] and L from Ackermann's formula for the poles of (I − L·C)·Φ.
///
/// All members: O(1), fixed-size, no allocation, no OS call. A bandwidth ≤ 0 or a
/// subinterval ≤ 0 leaves L zero (the observer then only predicts); the configuration loader
/// refuses both.
#include <Eigen/Core>

#include "firmware/model/joint_space.hpp"

namespace excavator::control {

class VelocityObserver {
 public:
  VelocityObserver(double subinterval_s, double bandwidth_rad_s);

  /// Starts at rest at `theta_rad` with no disturbance.
  void reset(const model::JointVector& theta_rad);

  /// A new reading `theta_rad`, `subintervals` (≥ 1) after the last one, with the law's
  /// acceleration `commanded_rad_s2` acting through them.
  void update(const model::JointVector& theta_rad, int subintervals, const model::JointVector& commanded_rad_s2);

  [[nodiscard]] const model::JointVector& theta_rad() const { return theta_rad_; }
  [[nodiscard]] const model::JointVector& theta_dot_rad_s() const { return theta_dot_rad_s_; }
  /// d: the joints' acceleration beyond the commanded one.
  [[nodiscard]] const model::JointVector& disturbance_rad_s2() const { return disturbance_rad_s2_; }
  /// L: the corrections of θ, θ̇ and d per radian of innovation (the same for every joint).
  [[nodiscard]] const Eigen::Vector3d& gain() const { return gain_; }

 private:
  double h_s_;
  Eigen::Vector3d gain_ = Eigen::Vector3d::Zero();
  model::JointVector theta_rad_ = model::JointVector::Zero();
  model::JointVector theta_dot_rad_s_ = model::JointVector::Zero();
  model::JointVector disturbance_rad_s2_ = model::JointVector::Zero();
};

}  // namespace excavator::control
