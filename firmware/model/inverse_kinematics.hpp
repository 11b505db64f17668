#pragma once
/// Closed-form inverse kinematics: tip position and bucket angle θ234 → (θ2, θ3, θ4).
///
/// The chain has two solutions for the boom/arm pair; the excavator digs with the arm folded
/// below the boom (θ3 < 0, "arm down"), which is the one returned.
/// O(1), no allocation. Failure is a status, never a NaN in the result.
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::model {

enum class IkStatus {
  ok,
  unreachable,           ///< the wrist lies beyond the boom+arm reach or inside its dead zone
  joint_limit_violated,  ///< a solution exists but leaves the configured joint limits
};

[[nodiscard]] const char* to_string(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::unreachable;
  JointVector theta_rad =
      JointVector::Zero();  ///< valid only when status == ok (else zeros or the out-of-limit solution)
  int violated_joint = -1;  ///< 0..2 when status == joint_limit_violated
};

[[nodiscard]] IkResult inverse_kinematics(const ExcavatorParameters& p, const PlaneVector& tip_m,
                                          double bucket_angle_rad);

/// True when every joint lies inside [lower, upper] (inclusive).
[[nodiscard]] bool within_joint_limits(const JointLimits& limits, const JointVector& theta_rad,
                                       int* violated_joint = nullptr);

}  // namespace excavator::model
