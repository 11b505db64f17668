#pragma once
/// Fixed-size vector and matrix types of the boom/arm/bucket chain.
///
/// The digging stroke is planar (θ1, the swing, is fixed), so the chain has three joints:
/// index 0 = θ2 (boom), 1 = θ3 (arm, relative to the boom), 2 = θ4 (bucket, relative to the arm).
/// Every type here is fixed-size: no Eigen type in the firmware may allocate.
#include <Eigen/Core>

namespace excavator::model {

inline constexpr int kJoints = 3;

using JointVector = Eigen::Matrix<double, kJoints, 1>;       ///< rad, rad/s, rad/s², N·m or N, by name
using JointMatrix = Eigen::Matrix<double, kJoints, kJoints>; ///< D, C, Γ, gains
using PlaneVector = Eigen::Vector2d;                         ///< (x, z) in the base frame X0Z0
using TipJacobian = Eigen::Matrix<double, 2, kJoints>;       ///< ∂(x, z)/∂θ, m/rad

/// Cylinder forces [boom, arm, bucket], N; positive pushes (extends) the cylinder.
using CylinderForces = Eigen::Matrix<double, kJoints, 1>;

}  // namespace excavator::model
