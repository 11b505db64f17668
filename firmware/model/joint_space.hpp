#pragma once
/// Fixed-size vector and matrix types of the boom/arm/bucket chain.
///
/// The digging stroke is planar (θ1, the swing, is fixed), so the chain has three joints:
/// index 0 = θ2 (boom), 1 = θ3 (arm, relative to the boom), 2 = θ4 (bucket, relative to the arm).
/// Every type here is fixed-size: no Eigen type in the firmware may allocate. The joint and
/// cylinder vectors are the port layer's (hal/io/joint_space.hpp), so the model's values cross
/// the hardware boundary as they are.
#include <Eigen/Core>

#include "hal/io/joint_space.hpp"

namespace excavator::model {

using hal::io::CylinderForces;
using hal::io::JointVector;
using hal::io::kJoints;

using JointMatrix = Eigen::Matrix<double, kJoints, kJoints>;  ///< D, C, Γ, gains
using PlaneVector = Eigen::Vector2d;                          ///< (x, z) in the base frame X0Z0
using TipJacobian = Eigen::Matrix<double, 2, kJoints>;        ///< ∂(x, z)/∂θ, m/rad

}  // namespace excavator::model
