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

LengthAndRate lever_cylinder(const LeverCylinderGeometry& g, double theta_rad) {
  const double ra = g.base_pin_radius_m;
  const double rb = g.rod_pin_radius_m;
  const double angle = theta_rad + g.pin_angle_offset_rad;
  const double length = std::sqrt(ra * ra + rb * rb - 2.0 * ra * rb * std::cos(angle));
  if (!(length > 0.0)) return {};
  return {true, length, ra * rb * std::sin(angle) / length};
}

double cross(const PlaneVector& a, const PlaneVector& b) { return a.x() * b.y() - a.y() * b.x(); }

LengthAndRate bucket_linkage(const BucketLinkageGeometry& g, double theta4_rad) {
  const double pin_angle = theta4_rad + g.bucket_pin_angle_rad;
  const PlaneVector k = g.bucket_pin_radius_m * PlaneVector(std::cos(pin_angle), std::sin(pin_angle));
  const PlaneVector k_rate = g.bucket_pin_radius_m * PlaneVector(-std::sin(pin_angle), std::cos(pin_angle));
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

CylinderState cylinder_state(const HydraulicParameters& h, const JointVector& theta_rad) {
  const LengthAndRate parts[kJoints] = {lever_cylinder(h.boom_geometry, theta_rad(0)),
                                        lever_cylinder(h.arm_geometry, theta_rad(1)),
                                        bucket_linkage(h.bucket_linkage, theta_rad(2))};
  CylinderState state;
  state.assembled = true;
  for (int i = 0; i < kJoints; ++i) {
    state.assembled = state.assembled && parts[i].assembled;
    state.length_m(i) = parts[i].length_m;
    state.moment_arm_m(i) = parts[i].dlength_dtheta_m;
  }
  return state;
}

JointMatrix moment_arm_matrix_Gamma(const HydraulicParameters& h, const JointVector& theta_rad) {
  return cylinder_state(h, theta_rad).moment_arm_m.asDiagonal();
}

}  // namespace excavator::model
