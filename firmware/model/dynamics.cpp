#include "firmware/model/dynamics.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace excavator::model {
namespace {

// The chain is easiest to write in absolute link angles φ = S·θ (φ2 = θ2, φ3 = θ2+θ3,
// φ4 = θ2+θ3+θ4), where S is lower-triangular ones. In φ the kinetic energy is ½·ωᵀ·M(φ)·ω with
// M_ij = k_ij·cos(φ_i − φ_j): the k_ij below are the constant mass–length products. Then
// D = Sᵀ·M·S, C = Sᵀ·C_φ·S and G = Sᵀ·G_φ, and every property of M carries over to D.
struct ChainCoefficients {
  JointMatrix k = JointMatrix::Zero();  // kg·m²
  JointVector gravity_moment_kg_m = JointVector::Zero();  // Σ m·r along each absolute link
};

ChainCoefficients chain_coefficients(const ExcavatorParameters& p, double payload_kg) {
  const double m2 = p.boom.mass_kg;
  const double m3 = p.arm.mass_kg;
  const double m4 = p.bucket.mass_kg + payload_kg;
  const double a2 = p.boom.length_m;
  const double a3 = p.arm.length_m;
  const double c2 = p.boom.com_from_joint_m;
  const double c3 = p.arm.com_from_joint_m;
  const double c4 = p.bucket.com_from_joint_m;
  ChainCoefficients cc;
  cc.k(0, 0) = p.boom.inertia_about_com_kg_m2 + m2 * c2 * c2 + (m3 + m4) * a2 * a2;
  cc.k(1, 1) = p.arm.inertia_about_com_kg_m2 + m3 * c3 * c3 + m4 * a3 * a3;
  cc.k(2, 2) = p.bucket.inertia_about_com_kg_m2 + m4 * c4 * c4;
  cc.k(0, 1) = cc.k(1, 0) = (m3 * c3 + m4 * a3) * a2;
  cc.k(0, 2) = cc.k(2, 0) = m4 * c4 * a2;
  cc.k(1, 2) = cc.k(2, 1) = m4 * c4 * a3;
  cc.gravity_moment_kg_m << m2 * c2 + (m3 + m4) * a2, m3 * c3 + m4 * a3, m4 * c4;
  return cc;
}

JointVector absolute_angles(const JointVector& theta) {
  return JointVector(theta(0), theta(0) + theta(1), theta(0) + theta(1) + theta(2));
}

// Sᵀ·A·S for the lower-triangular ones S, written out: (Sᵀ·A·S)_ij = Σ_{a≥i} Σ_{b≥j} A_ab.
JointMatrix congruence_with_s(const JointMatrix& a) {
  JointMatrix out;
  for (int i = 0; i < kJoints; ++i) {
    for (int j = 0; j < kJoints; ++j) {
      double sum = 0.0;
      for (int r = i; r < kJoints; ++r) {
        for (int c = j; c < kJoints; ++c) sum += a(r, c);
      }
      out(i, j) = sum;
    }
  }
  return out;
}

// Sᵀ·v: (Sᵀ·v)_i = Σ_{a≥i} v_a.
JointVector transpose_s_times(const JointVector& v) {
  return JointVector(v(0) + v(1) + v(2), v(1) + v(2), v(2));
}

}  // namespace

RigidBodyTerms rigid_body_terms(const ExcavatorParameters& p, const JointVector& theta_rad,
                                const JointVector& theta_dot_rad_s, double payload_kg,
                                CoriolisModel coriolis) {
  const ChainCoefficients cc = chain_coefficients(p, payload_kg);
  const JointVector phi = absolute_angles(theta_rad);
  const JointVector omega = absolute_angles(theta_dot_rad_s);  // S·θ̇, same sums
  JointMatrix m_phi;
  JointMatrix c_phi;
  for (int i = 0; i < kJoints; ++i) {
    for (int j = 0; j < kJoints; ++j) {
      const double d = phi(i) - phi(j);
      m_phi(i, j) = cc.k(i, j) * std::cos(d);
      // Christoffel form in φ: C_ij = k_ij·sin(φ_i − φ_j)·ω_j. Then Ṁ − 2C has entries
      // −k_ij·sin(φ_i − φ_j)·(ω_i + ω_j), which is skew because k is symmetric and sin odd.
      c_phi(i, j) = cc.k(i, j) * std::sin(d) * omega(j);
    }
  }
  JointVector g_phi;
  for (int i = 0; i < kJoints; ++i) {
    g_phi(i) = p.gravity_m_s2 * cc.gravity_moment_kg_m(i) * std::cos(phi(i));
  }
  RigidBodyTerms terms;
  terms.inertia_D = congruence_with_s(m_phi);
  terms.coriolis_C = coriolis == CoriolisModel::full ? congruence_with_s(c_phi) : JointMatrix::Zero();
  terms.gravity_G_Nm = transpose_s_times(g_phi);
  return terms;
}

JointVector friction_torque_Nm(const ExcavatorParameters& p, const JointVector& theta_dot_rad_s) {
  return p.viscous_friction_Nms_rad.cwiseProduct(theta_dot_rad_s);
}

JointVector inverse_dynamics_Nm(const ExcavatorParameters& p, const JointVector& theta_rad,
                                const JointVector& theta_dot_rad_s, const JointVector& theta_ddot_rad_s2,
                                double payload_kg, CoriolisModel coriolis) {
  const RigidBodyTerms t = rigid_body_terms(p, theta_rad, theta_dot_rad_s, payload_kg, coriolis);
  JointVector tau = t.gravity_G_Nm + friction_torque_Nm(p, theta_dot_rad_s);
  tau.noalias() += t.inertia_D * theta_ddot_rad_s2;
  tau.noalias() += t.coriolis_C * theta_dot_rad_s;
  return tau;
}

JointVector forward_dynamics_rad_s2(const ExcavatorParameters& p, const JointVector& theta_rad,
                                    const JointVector& theta_dot_rad_s, const JointVector& torque_Nm,
                                    double payload_kg) {
  const RigidBodyTerms t = rigid_body_terms(p, theta_rad, theta_dot_rad_s, payload_kg);
  JointVector rhs = torque_Nm - t.gravity_G_Nm - friction_torque_Nm(p, theta_dot_rad_s);
  rhs.noalias() -= t.coriolis_C * theta_dot_rad_s;
  // D is symmetric positive definite: LLᵀ is the cheapest stable solve (fixed size, no heap).
  return t.inertia_D.llt().solve(rhs);
}

double kinetic_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad,
                        const JointVector& theta_dot_rad_s, double payload_kg) {
  const RigidBodyTerms t = rigid_body_terms(p, theta_rad, theta_dot_rad_s, payload_kg, CoriolisModel::neglected);
  return 0.5 * theta_dot_rad_s.dot(t.inertia_D * theta_dot_rad_s);
}

double potential_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad, double payload_kg) {
  const ChainCoefficients cc = chain_coefficients(p, payload_kg);
  const JointVector phi = absolute_angles(theta_rad);
  // z of each centre of mass is a sum of link sines; grouping by absolute angle gives
  // V = g·Σ_i (Σ m·r)_i·sin(φ_i), whose θ-gradient is exactly G above.
  double v = 0.0;
  for (int i = 0; i < kJoints; ++i) v += cc.gravity_moment_kg_m(i) * std::sin(phi(i));
  return p.gravity_m_s2 * v;
}

}  // namespace excavator::model
