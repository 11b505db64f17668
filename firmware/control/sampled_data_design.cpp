#include "firmware/control/sampled_data_design.hpp"

#include <Eigen/LU>
#include <cmath>

namespace excavator::control {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

// The loop's state [e, ė, a_{k−1}] and its input a_k.
struct LoopModel {
  Matrix3 phi = Matrix3::Zero();
  Vector3 gamma = Vector3::Zero();
};

LoopModel loop_model(const HeldLag& lag) {
  const double h = lag.sample_period_s;
  const double s1 = ramp_first_integral_s(lag);
  const double s2 = ramp_second_integral_s2(lag);
  LoopModel m;
  m.phi << 1.0, h, 0.5 * h * h - s2, 0.0, 1.0, h - s1, 0.0, 0.0, 0.0;
  m.gamma << s2, s1, 1.0;
  return m;
}

}  // namespace

SampledDesign design_sampled_gains(const TransientSpec& spec, const HeldLag& lag, double actuator_pole_z) {
  SampledDesign out;
  const GainDesign continuous = design_pd_gains(spec);
  if (continuous.status != GainDesignStatus::ok || !(lag.sample_period_s > 0.0) || !(lag.time_constant_s >= 0.0) ||
      !(actuator_pole_z > -1.0 && actuator_pole_z < 1.0)) {
    return out;
  }
  const double zeta = continuous.gains.damping_ratio;
  const double wn = continuous.gains.natural_frequency_rad_s;
  const double h = lag.sample_period_s;
  const double radius = std::exp(-zeta * wn * h);
  const double angle = wn * std::sqrt(1.0 - zeta * zeta) * h;
  // p(z) = (z² − 2r·cos φ·z + r²)(z − z3) = z³ + c2·z² + c1·z + c0.
  const double b1 = -2.0 * radius * std::cos(angle);
  const double b0 = radius * radius;
  const double z3 = actuator_pole_z;
  const double c2 = b1 - z3;
  const double c1 = b0 - b1 * z3;
  const double c0 = -b0 * z3;

  // Ackermann: K = [0 0 1]·[Γ ΦΓ Φ²Γ]⁻¹·p(Φ).
  const LoopModel m = loop_model(lag);
  Matrix3 controllability;
  controllability.col(0) = m.gamma;
  controllability.col(1) = m.phi * m.gamma;
  controllability.col(2) = m.phi * controllability.col(1);
  // The closed-form 3×3 inverse (no LU object: nothing of Eigen's dynamic machinery).
  Matrix3 inverse;
  bool invertible = false;
  controllability.computeInverseWithCheck(inverse, invertible);
  if (!invertible) return out;
  const Matrix3 phi2 = m.phi * m.phi;
  const Matrix3 p_phi = phi2 * m.phi + c2 * phi2 + c1 * m.phi + c0 * Matrix3::Identity();
  const Eigen::RowVector3d last_row = inverse.row(2);
  const Eigen::RowVector3d k = last_row * p_phi;
  if (!k.allFinite()) return out;
  out.status = SampledDesignStatus::ok;
  out.gains.ke_1_s2 = k(0);
  out.gains.kv_1_s = k(1);
  out.gains.ka = k(2);
  out.pole_radius = radius;
  return out;
}

}  // namespace excavator::control
