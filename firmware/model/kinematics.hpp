#pragma once
/// Forward kinematics of the boom/arm/bucket chain, Eq. (1) of the paper, and the tip Jacobian.
///
/// Base frame X0Z0: origin on the swing axis at the height of the boom-foot pin, x forward,
/// z up. θ2 is the boom's angle from x0; θ3 and θ4 are relative (arm to boom, bucket to arm),
/// so the bucket's absolute angle is θ234 = θ2 + θ3 + θ4.
/// All functions: O(1), no allocation, no failure mode.
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::model {

/// Bucket tip (x, z) in m, Eq. (1).
PlaneVector tip_position_m(const ExcavatorParameters& p, const JointVector& theta_rad);

/// Joint 4 (the arm tip, where the bucket turns) in m.
PlaneVector wrist_position_m(const ExcavatorParameters& p, const JointVector& theta_rad);

/// θ234: the absolute angle of the line joint 4 → bucket tip, rad.
double bucket_angle_rad(const JointVector& theta_rad);

/// ∂(x_tip, z_tip)/∂θ, m/rad. Maps joint rates to tip velocity and, transposed, a tip force
/// to the joint torques it produces (τ = Jᵀ f).
TipJacobian tip_jacobian(const ExcavatorParameters& p, const JointVector& theta_rad);

}  // namespace excavator::model
