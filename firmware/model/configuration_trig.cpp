#include "firmware/model/configuration_trig.hpp"

#include <cmath>

namespace excavator::model {

namespace {

// The differences φ0 − φ1, φ0 − φ2, φ1 − φ2, each one subtraction.
JointVector pair_differences(const JointVector& phi) {
  return JointVector(phi(0) - phi(1), phi(0) - phi(2), phi(1) - phi(2));
}

// Kept out of line, each on its own: GCC turns a sine and a cosine of one value within one
// function into a single sincos call, but with both paths in one function it merges their
// cosines ahead of the branch and leaves every call separate.
[[gnu::noinline]] LinkPairTrig pair_sines_and_cosines(const JointVector& phi) {
  const JointVector d = pair_differences(phi);
  return {JointVector(std::cos(d(0)), std::cos(d(1)), std::cos(d(2))),
          JointVector(std::sin(d(0)), std::sin(d(1)), std::sin(d(2))), true};
}

[[gnu::noinline]] LinkPairTrig pair_cosines(const JointVector& phi) {
  const JointVector d = pair_differences(phi);
  return {JointVector(std::cos(d(0)), std::cos(d(1)), std::cos(d(2))), JointVector::Zero(), false};
}

}  // namespace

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

LinkPairTrig link_pair_trig(const LinkAngleTrig& link, PairSines sines) {
  return sines == PairSines::computed ? pair_sines_and_cosines(link.angle_rad) : pair_cosines(link.angle_rad);
}

ConfigurationTrig configuration_trig(const JointVector& theta_rad, PairSines sines) {
  const LinkAngleTrig link = link_angle_trig(theta_rad);
  return {link, link_pair_trig(link, sines)};
}

}  // namespace excavator::model
