#include "firmware/model/configuration_trig.hpp"

#include <cmath>

namespace excavator::model {

LinkAngleTrig link_angle_trig(const JointVector& theta_rad) {
  // The same sums as kinematics.cpp and dynamics.cpp have always formed: φ3 = θ2 + θ3, then
  // φ4 = φ3 + θ4, in this order on every target (bucket_angle_rad(θ) adds alike; Eigen's θ.sum()
  // does only where it vectorises).
  const double phi2 = theta_rad(0);
  const double phi3 = phi2 + theta_rad(1);
  const double phi4 = phi3 + theta_rad(2);
  // A sine and a cosine of the same value in one function: GCC makes them one sincos call.
  return {JointVector(phi2, phi3, phi4), JointVector(std::cos(phi2), std::cos(phi3), std::cos(phi4)),
          JointVector(std::sin(phi2), std::sin(phi3), std::sin(phi4))};
}

LinkAngleTrig link_angle_trig_near(const LinkAngleTrig& near, const JointVector& theta_rad) {
  const double phi2 = theta_rad(0);
  const double phi3 = phi2 + theta_rad(1);
  const double phi4 = phi3 + theta_rad(2);
  const JointVector phi(phi2, phi3, phi4);
  const JointVector delta = phi - near.angle_rad;
  if (!(delta.cwiseAbs().maxCoeff() <= kNearAngle_rad)) return link_angle_trig(theta_rad);  // NaN too
  LinkAngleTrig t;
  t.angle_rad = phi;
  for (int i = 0; i < kJoints; ++i) {
    const double d = delta(i);
    const double d2 = d * d;
    // sin δ and 1 − cos δ by their series (1 − cos δ directly, not 1 minus a rounded cosine).
    const double sin_d = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0));
    const double one_minus_cos_d = d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    // cos(a + δ) = cos a − (cos a·(1 − cos δ) + sin a·sin δ), and likewise the sine.
    t.cos(i) = near.cos(i) - (near.cos(i) * one_minus_cos_d + near.sin(i) * sin_d);
    t.sin(i) = near.sin(i) - (near.sin(i) * one_minus_cos_d - near.cos(i) * sin_d);
  }
  return t;
}

LinkPairTrig link_pair_trig(const LinkAngleTrig& link, PairSines /*sines*/) {
  const JointVector& c = link.cos;
  const JointVector& s = link.sin;
  // cos(a − b) = cos a·cos b + sin a·sin b; sin(a − b) = sin a·cos b − cos a·sin b.
  return {JointVector(c(0) * c(1) + s(0) * s(1), c(0) * c(2) + s(0) * s(2), c(1) * c(2) + s(1) * s(2)),
          JointVector(s(0) * c(1) - c(0) * s(1), s(0) * c(2) - c(0) * s(2), s(1) * c(2) - c(1) * s(2)), true};
}

ConfigurationTrig configuration_trig(const JointVector& theta_rad, PairSines sines) {
  const LinkAngleTrig link = link_angle_trig(theta_rad);
  return {link, link_pair_trig(link, sines)};
}

GeometryTrig geometry_trig(const ExcavatorParameters& p) {
  const HydraulicParameters& h = p.hydraulics;
  const double offsets[kJoints] = {h.boom_geometry.pin_angle_offset_rad, h.arm_geometry.pin_angle_offset_rad,
                                   h.bucket_linkage.bucket_pin_angle_rad};
  GeometryTrig g;
  for (int i = 0; i < kJoints; ++i) {
    g.pin_offset_cos(i) = std::cos(offsets[i]);
    g.pin_offset_sin(i) = std::sin(offsets[i]);
  }
  g.attack_offset_cos = std::cos(p.bucket_attack_offset_rad);
  g.attack_offset_sin = std::sin(p.bucket_attack_offset_rad);
  return g;
}

}  // namespace excavator::model
