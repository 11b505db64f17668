#pragma once
/// Forward kinematics of the boom/arm/bucket chain, Eq. (1) of the paper, and the tip Jacobian.
///
/// Base frame X0Z0: origin on the swing axis at the height of the boom-foot pin, x forward,
/// z up. θ2 is the boom's angle from x0; θ3 and θ4 are relative (arm to boom, bucket to arm),
/// so the bucket's absolute angle is θ234 = θ2 + θ3 + θ4.
/// Each function comes twice: from θ, and from the link angles' sines and cosines computed
/// once for a configuration (configuration_trig.hpp), which returns the same bits without
/// calling the C library again.
/// All functions: O(1), no allocation, no failure mode.
#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::model {

/// Bucket tip (x, z) in m, Eq. (1).
[[nodiscard]] PlaneVector tip_position_m(const ExcavatorParameters& p, const JointVector& theta_rad);

/// Joint 4 (the arm tip, where the bucket turns) in m.
[[nodiscard]] PlaneVector wrist_position_m(const ExcavatorParameters& p, const JointVector& theta_rad);

/// θ234: the absolute angle of the line joint 4 → bucket tip, rad, added as (θ2 + θ3) + θ4 on
/// every target (bit for bit link_angle_trig(θ).angle_rad(2)).
[[nodiscard]] double bucket_angle_rad(const JointVector& theta_rad);

/// ∂(x_tip, z_tip)/∂θ, m/rad. Maps joint rates to tip velocity and, transposed, a tip force
/// to the joint torques it produces (τ = Jᵀ f).
[[nodiscard]] TipJacobian tip_jacobian(const ExcavatorParameters& p, const JointVector& theta_rad);

/// The same four from the link angles' table of one configuration (link_angle_trig(θ)): bit
/// for bit the results from that θ.
[[nodiscard]] PlaneVector tip_position_m(const ExcavatorParameters& p, const LinkAngleTrig& link);
[[nodiscard]] PlaneVector wrist_position_m(const ExcavatorParameters& p, const LinkAngleTrig& link);
/// φ4 = θ234 as the table holds it (equal to bucket_angle_rad(θ)).
[[nodiscard]] double bucket_angle_rad(const LinkAngleTrig& link);
[[nodiscard]] TipJacobian tip_jacobian(const ExcavatorParameters& p, const LinkAngleTrig& link);

}  // namespace excavator::model
