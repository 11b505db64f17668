#include "firmware/model/kinematics.hpp"

namespace excavator::model {

PlaneVector wrist_position_m(const ExcavatorParameters& p, const LinkAngleTrig& link) {
  return {p.swing_offset_a1_m + p.boom.length_m * link.cos(0) + p.arm.length_m * link.cos(1),
          p.boom.length_m * link.sin(0) + p.arm.length_m * link.sin(1)};
}

PlaneVector tip_position_m(const ExcavatorParameters& p, const LinkAngleTrig& link) {
  return wrist_position_m(p, link) + p.bucket.length_m * PlaneVector(link.cos(2), link.sin(2));
}

double bucket_angle_rad(const LinkAngleTrig& link) { return link.angle_rad(2); }

TipJacobian tip_jacobian(const ExcavatorParameters& p, const LinkAngleTrig& link) {
  // Column j is the velocity of the tip for a unit rate of joint j: the sum over the links
  // beyond joint j of each link vector turned by +90°.
  const PlaneVector boom = p.boom.length_m * PlaneVector(-link.sin(0), link.cos(0));
  const PlaneVector arm = p.arm.length_m * PlaneVector(-link.sin(1), link.cos(1));
  const PlaneVector bucket = p.bucket.length_m * PlaneVector(-link.sin(2), link.cos(2));
  TipJacobian j;
  j.col(2) = bucket;
  j.col(1) = arm + bucket;
  j.col(0) = boom + arm + bucket;
  return j;
}

PlaneVector wrist_position_m(const ExcavatorParameters& p, const JointVector& theta_rad) {
  return wrist_position_m(p, link_angle_trig(theta_rad));
}

PlaneVector tip_position_m(const ExcavatorParameters& p, const JointVector& theta_rad) {
  return tip_position_m(p, link_angle_trig(theta_rad));
}

// Added in sequence, (θ2 + θ3) + θ4, as link_angle_trig() forms φ4: Eigen's sum() adds in that
// order only where it vectorises (x86-64, aarch64); its scalar reduction (armhf) pairs θ3 + θ4 first.
double bucket_angle_rad(const JointVector& theta_rad) { return (theta_rad(0) + theta_rad(1)) + theta_rad(2); }

TipJacobian tip_jacobian(const ExcavatorParameters& p, const JointVector& theta_rad) {
  return tip_jacobian(p, link_angle_trig(theta_rad));
}

}  // namespace excavator::model
