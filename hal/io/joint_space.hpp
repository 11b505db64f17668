#pragma once
/// The machine's vocabulary at the hardware boundary: three joints (θ2 boom, θ3 arm, θ4 bucket;
/// the swing θ1 is fixed during a dig) and three cylinders, as fixed-size Eigen vectors.
///
/// The port layer (hal/io) and everything above it, the firmware's model included, use these
/// types, so a value crosses the boundary without conversion. Fixed-size: nothing allocates.
#include <Eigen/Core>

namespace hal::io {

inline constexpr int kJoints = 3;

/// Index 0 = θ2 (boom), 1 = θ3 (arm, relative to the boom), 2 = θ4 (bucket, relative to the arm).
/// rad, rad/s, rad/s², N·m or N, as the variable's name says.
using JointVector = Eigen::Matrix<double, kJoints, 1>;

/// Cylinder forces [boom, arm, bucket], N; positive pushes (extends) the cylinder.
using CylinderForces = Eigen::Matrix<double, kJoints, 1>;

}  // namespace hal::io
