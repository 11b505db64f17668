#include "firmware/model/kinematics.hpp"

#include <cmath>

namespace excavator::model {

PlaneVector wrist_position_m(const ExcavatorParameters& p, const JointVector& theta_rad) {
  const double phi2 = theta_rad(0);
  const double phi3 = phi2 + theta_rad(1);
  return {p.swing_offset_a1_m + p.boom.length_m * std::cos(phi2) + p.arm.length_m * std::cos(phi3),
          p.boom.length_m * std::sin(phi2) + p.arm.length_m * std::sin(phi3)};
}

PlaneVector tip_position_m(const ExcavatorParameters& p, const JointVector& theta_rad) {
  const double phi4 = bucket_angle_rad(theta_rad);
  return wrist_position_m(p, theta_rad) +
         p.bucket.length_m * PlaneVector(std::cos(phi4), std::sin(phi4));
}

double bucket_angle_rad(const JointVector& theta_rad) { return theta_rad.sum(); }

TipJacobian tip_jacobian(const ExcavatorParameters& p, const JointVector& theta_rad) {
  const double phi2 = theta_rad(0);
  const double phi3 = phi2 + theta_rad(1);
  const double phi4 = phi3 + theta_rad(2);
  // Column j is the velocity of the tip for a unit rate of joint j: the sum over the links
  // beyond joint j of each link vector turned by +90°.
  const PlaneVector boom = p.boom.length_m * PlaneVector(-std::sin(phi2), std::cos(phi2));
  const PlaneVector arm = p.arm.length_m * PlaneVector(-std::sin(phi3), std::cos(phi3));
  const PlaneVector bucket = p.bucket.length_m * PlaneVector(-std::sin(phi4), std::cos(phi4));
  TipJacobian j;
  j.col(2) = bucket;
  j.col(1) = arm + bucket;
  j.col(0) = boom + arm + bucket;
  return j;
}

}  // namespace excavator::model
