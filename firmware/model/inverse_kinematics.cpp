#include "firmware/model/inverse_kinematics.hpp"

#include <cmath>
#include <numbers>

namespace excavator::model {
namespace {

double wrap_to_pi(double angle_rad) {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad, two_pi);  // (−2π, 2π)
  if (a > std::numbers::pi) a -= two_pi;
  if (a <= -std::numbers::pi) a += two_pi;
  return a;
}

}  // namespace

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::ok: return "ok";
    case IkStatus::unreachable: return "unreachable";
    case IkStatus::joint_limit_violated: return "joint_limit_violated";
  }
  return "unknown";
}

bool within_joint_limits(const JointLimits& limits, const JointVector& theta_rad, int* violated_joint) {
  for (int i = 0; i < kJoints; ++i) {
    if (!(theta_rad(i) >= limits.lower_rad(i) && theta_rad(i) <= limits.upper_rad(i))) {
      if (violated_joint != nullptr) *violated_joint = i;
      return false;
    }
  }
  return true;
}

IkResult inverse_kinematics(const ExcavatorParameters& p, const PlaneVector& tip_m, double bucket_angle_rad) {
  IkResult result;
  if (!std::isfinite(tip_m.x()) || !std::isfinite(tip_m.y()) || !std::isfinite(bucket_angle_rad)) {
    return result;  // unreachable: no finite pose reaches a non-finite target
  }
  const double a2 = p.boom.length_m;
  const double a3 = p.arm.length_m;
  const double a4 = p.bucket.length_m;
  // Joint 4 sits one bucket length back from the tip along θ234; relative to joint 2 it is r.
  const double rx = tip_m.x() - a4 * std::cos(bucket_angle_rad) - p.swing_offset_a1_m;
  const double rz = tip_m.y() - a4 * std::sin(bucket_angle_rad);
  const double cos_theta3 = (rx * rx + rz * rz - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
  if (!(cos_theta3 >= -1.0 && cos_theta3 <= 1.0)) {
    return result;
  }
  const double theta3 = -std::acos(cos_theta3);  // arm-down branch
  const double theta2 = std::atan2(rz, rx) - std::atan2(a3 * std::sin(theta3), a2 + a3 * std::cos(theta3));
  // θ234 may come from a continuous (unwrapped) tangent angle; a revolute joint's angle is
  // only defined modulo 2π, and every joint range lies within (−π, π], so wrap there.
  result.theta_rad = JointVector(wrap_to_pi(theta2), theta3, wrap_to_pi(bucket_angle_rad - theta2 - theta3));
  int violated = -1;
  if (!within_joint_limits(p.joint_limits, result.theta_rad, &violated)) {
    result.status = IkStatus::joint_limit_violated;
    result.violated_joint = violated;
    return result;
  }
  result.status = IkStatus::ok;
  return result;
}

}  // namespace excavator::model
