#include "firmware/model/hydraulic_cylinders.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace excavator::model {
namespace {

struct LengthAndRate {
  bool assembled = false;
  double length_m = 0.0;
  double dlength_dtheta_m = 0.0;
};

// `cos_angle`, `sin_angle`: of θ + the pin angle offset.
LengthAndRate lever_cylinder(const LeverCylinderGeometry& g, double cos_angle, double sin_angle) {
  const double ra = g.base_pin_radius_m;
  const double rb = g.rod_pin_radius_m;
  const double length = std::sqrt(ra * ra + rb * rb - 2.0 * ra * rb * cos_angle);
  if (!(length > 0.0)) return {};
  return {true, length, ra * rb * sin_angle / length};
}

double cross(const PlaneVector& a, const PlaneVector& b) { return a.x() * b.y() - a.y() * b.x(); }

// `cos_pin`, `sin_pin`: of θ4 + the bucket pin angle.
LengthAndRate bucket_linkage(const BucketLinkageGeometry& g, double cos_pin, double sin_pin) {
  const PlaneVector k = g.bucket_pin_radius_m * PlaneVector(cos_pin, sin_pin);
  const PlaneVector k_rate = g.bucket_pin_radius_m * PlaneVector(-sin_pin, cos_pin);
  // H is where the rocker circle (centre I) meets the coupler circle (centre K).
  const PlaneVector ik = k - g.rocker_pivot_m;
  const double d = ik.norm();
  const double r1 = g.rocker_length_m;
  const double r2 = g.coupler_length_m;
  if (!(d > std::abs(r1 - r2) && d < r1 + r2)) return {};
  const double along = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d);
  const double across = std::sqrt(std::max(r1 * r1 - along * along, 0.0));
  const PlaneVector u = ik / d;
  const PlaneVector h = g.rocker_pivot_m + along * u + g.assembly_branch * across * PlaneVector(-u.y(), u.x());
  // Velocity closure: H moves on the rocker circle, (H − I)·Ḣ = 0, and the coupler keeps its
  // length, (H − K)·(Ḣ − K̇) = 0. The 2×2 determinant vanishes only at the toggle positions.
  const PlaneVector hi = h - g.rocker_pivot_m;
  const PlaneVector hk = h - k;
  const double det = cross(hi, hk);
  if (!(std::abs(det) > 1e-12)) return {};
  const double rhs = hk.dot(k_rate);
  // Solve [hiᵀ; hkᵀ]·Ḣ = [0; rhs] by Cramer's rule.
  const PlaneVector h_rate(-hi.y() * rhs / det, hi.x() * rhs / det);
  const PlaneVector rod = h - g.cylinder_base_m;
  const double length = rod.norm();
  return {true, length, rod.dot(h_rate) / length};
}

double piston_area_m2(double bore_m) { return std::numbers::pi / 4.0 * bore_m * bore_m; }

}  // namespace

CylinderForceLimits cylinder_force_limits(const HydraulicParameters& h) {
  CylinderForceLimits limits;
  const CylinderSizing* sizes[kJoints] = {&h.boom, &h.arm, &h.bucket};
  for (int i = 0; i < kJoints; ++i) {
    const CylinderSizing& s = *sizes[i];
    const double count = static_cast<double>(s.count);
    limits.push_N(i) = count * h.system_pressure_Pa * piston_area_m2(s.bore_m);
    limits.pull_N(i) = count * h.system_pressure_Pa * (piston_area_m2(s.bore_m) - piston_area_m2(s.rod_m));
  }
  return limits;
}

int saturate_cylinder_forces(const CylinderForceLimits& limits, CylinderForces& forces_N) {
  int clamped = 0;
  for (int i = 0; i < kJoints; ++i) {
    const double f = std::clamp(forces_N(i), -limits.pull_N(i), limits.push_N(i));
    if (f != forces_N(i)) ++clamped;
    forces_N(i) = f;
  }
  return clamped;
}

PinAngleTrig pin_angle_trig(const HydraulicParameters& h, const JointVector& theta_rad) {
  const double boom = theta_rad(0) + h.boom_geometry.pin_angle_offset_rad;
  const double arm = theta_rad(1) + h.arm_geometry.pin_angle_offset_rad;
  const double bucket = theta_rad(2) + h.bucket_linkage.bucket_pin_angle_rad;
  return {JointVector(std::cos(boom), std::cos(arm), std::cos(bucket)),
          JointVector(std::sin(boom), std::sin(arm), std::sin(bucket))};
}

PinAngleTrig pin_angle_trig(const GeometryTrig& geometry, const ConfigurationTrig& trig) {
  // The joint angles' own sines and cosines: θ2 = φ2 is a link angle, θ3 = −(φ2 − φ3) and
  // θ4 = −(φ3 − φ4) are pair differences (cos even, sin odd).
  const JointVector joint_cos(trig.link.cos(0), trig.pair.cos(0), trig.pair.cos(2));
  const JointVector joint_sin(trig.link.sin(0), -trig.pair.sin(0), -trig.pair.sin(2));
  const JointVector& oc = geometry.pin_offset_cos;
  const JointVector& os = geometry.pin_offset_sin;
  // cos(a + b) = cos a·cos b − sin a·sin b; sin(a + b) = sin a·cos b + cos a·sin b.
  return {joint_cos.cwiseProduct(oc) - joint_sin.cwiseProduct(os),
          joint_sin.cwiseProduct(oc) + joint_cos.cwiseProduct(os)};
}

CylinderState cylinder_state(const HydraulicParameters& h, const PinAngleTrig& pins) {
  const LengthAndRate parts[kJoints] = {lever_cylinder(h.boom_geometry, pins.cos(0), pins.sin(0)),
                                        lever_cylinder(h.arm_geometry, pins.cos(1), pins.sin(1)),
                                        bucket_linkage(h.bucket_linkage, pins.cos(2), pins.sin(2))};
  CylinderState state;
  state.assembled = true;
  for (int i = 0; i < kJoints; ++i) {
    state.assembled = state.assembled && parts[i].assembled;
    state.length_m(i) = parts[i].length_m;
    state.moment_arm_m(i) = parts[i].dlength_dtheta_m;
  }
  return state;
}

CylinderState cylinder_state(const HydraulicParameters& h, const JointVector& theta_rad) {
  return cylinder_state(h, pin_angle_trig(h, theta_rad));
}

JointMatrix moment_arm_matrix_Gamma(const HydraulicParameters& h, const JointVector& theta_rad) {
  return cylinder_state(h, theta_rad).moment_arm_m.asDiagonal();
}

}  // namespace excavator::model
