#include "firmware/model/dynamics.hpp"

#include <cmath>

#include "firmware/model/positive_definite_solve.hpp"

namespace excavator::model {
namespace {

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
JointVector transpose_s_times(const JointVector& v) { return JointVector(v(0) + v(1) + v(2), v(1) + v(2), v(2)); }

// ω = S·θ̇, the absolute link rates: the same sums as φ = S·θ.
JointVector link_rates(const JointVector& theta_dot_rad_s) {
  return JointVector(theta_dot_rad_s(0), theta_dot_rad_s(0) + theta_dot_rad_s(1),
                     theta_dot_rad_s(0) + theta_dot_rad_s(1) + theta_dot_rad_s(2));
}

// cos and sin of φi − φi, which the direct call gives as 1 and 0 for a finite angle and NaN
// for a non-finite one: φi − φi is 0 or NaN, so 1 + (φi − φi) and (φi − φi) give the same.
double cos_of_own_difference(double phi) { return 1.0 + (phi - phi); }
double sin_of_own_difference(double phi) { return phi - phi; }

// The sines of the pair differences, for a table computed without them.
JointVector pair_sines(const LinkAngleTrig& link) {
  const JointVector& phi = link.angle_rad;
  return JointVector(std::sin(phi(0) - phi(1)), std::sin(phi(0) - phi(2)), std::sin(phi(1) - phi(2)));
}

// M_ij = k_ij·cos(φi − φj) in absolute link angles (see chain_coefficients), filled from the
// three distinct differences (cos is even).
JointMatrix link_frame_inertia(const ChainCoefficients& cc, const ConfigurationTrig& trig) {
  const JointVector& phi = trig.link.angle_rad;
  const JointVector& c = trig.pair.cos;
  JointMatrix m;
  m(0, 0) = cc.k(0, 0) * cos_of_own_difference(phi(0));
  m(1, 1) = cc.k(1, 1) * cos_of_own_difference(phi(1));
  m(2, 2) = cc.k(2, 2) * cos_of_own_difference(phi(2));
  m(0, 1) = cc.k(0, 1) * c(0);
  m(1, 0) = cc.k(1, 0) * c(0);
  m(0, 2) = cc.k(0, 2) * c(1);
  m(2, 0) = cc.k(2, 0) * c(1);
  m(1, 2) = cc.k(1, 2) * c(2);
  m(2, 1) = cc.k(2, 1) * c(2);
  return m;
}

// Christoffel form in φ: C_ij = k_ij·sin(φi − φj)·ω_j. Then Ṁ − 2C has entries
// −k_ij·sin(φi − φj)·(ωi + ωj), which is skew because k is symmetric and sin odd. The pairs
// with i > j take the negated sine of (j, i) (sin is odd).
JointMatrix link_frame_coriolis(const ChainCoefficients& cc, const JointVector& phi, const JointVector& s,
                                const JointVector& omega) {
  JointMatrix c;
  c(0, 0) = cc.k(0, 0) * sin_of_own_difference(phi(0)) * omega(0);
  c(1, 1) = cc.k(1, 1) * sin_of_own_difference(phi(1)) * omega(1);
  c(2, 2) = cc.k(2, 2) * sin_of_own_difference(phi(2)) * omega(2);
  c(0, 1) = cc.k(0, 1) * s(0) * omega(1);
  c(1, 0) = cc.k(1, 0) * -s(0) * omega(0);
  c(0, 2) = cc.k(0, 2) * s(1) * omega(2);
  c(2, 0) = cc.k(2, 0) * -s(1) * omega(0);
  c(1, 2) = cc.k(1, 2) * s(2) * omega(2);
  c(2, 1) = cc.k(2, 1) * -s(2) * omega(1);
  return c;
}

}  // namespace

// The chain is easiest to write in absolute link angles φ = S·θ (φ2 = θ2, φ3 = θ2+θ3,
// φ4 = θ2+θ3+θ4), where S is lower-triangular ones. In φ the kinetic energy is ½·ωᵀ·M(φ)·ω with
// M_ij = k_ij·cos(φ_i − φ_j): the k_ij below are the constant mass–length products. Then
// D = Sᵀ·M·S, C = Sᵀ·C_φ·S and G = Sᵀ·G_φ, and every property of M carries over to D.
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
  cc.gravity_m_s2 = p.gravity_m_s2;
  return cc;
}

RigidBodyTerms rigid_body_terms(const ChainCoefficients& chain, const ConfigurationTrig& trig,
                                const JointVector& theta_dot_rad_s, CoriolisModel coriolis) {
  RigidBodyTerms terms;
  terms.inertia_D = congruence_with_s(link_frame_inertia(chain, trig));
  if (coriolis == CoriolisModel::full) {
    const JointVector omega = link_rates(theta_dot_rad_s);
    if (trig.pair.has_sines) {
      terms.coriolis_C = congruence_with_s(link_frame_coriolis(chain, trig.link.angle_rad, trig.pair.sin, omega));
    } else {
      terms.coriolis_C =
          congruence_with_s(link_frame_coriolis(chain, trig.link.angle_rad, pair_sines(trig.link), omega));
    }
  }
  JointVector g_phi;
  for (int i = 0; i < kJoints; ++i) {
    g_phi(i) = chain.gravity_m_s2 * chain.gravity_moment_kg_m(i) * trig.link.cos(i);
  }
  terms.gravity_G_Nm = transpose_s_times(g_phi);
  return terms;
}

RigidBodyTerms rigid_body_terms(const ExcavatorParameters& p, const JointVector& theta_rad,
                                const JointVector& theta_dot_rad_s, double payload_kg, CoriolisModel coriolis) {
  return rigid_body_terms(chain_coefficients(p, payload_kg), configuration_trig(theta_rad, pair_sines_for(coriolis)),
                          theta_dot_rad_s, coriolis);
}

JointMatrix inertia_matrix_D(const ChainCoefficients& chain, const ConfigurationTrig& trig) {
  return congruence_with_s(link_frame_inertia(chain, trig));
}

JointVector inertia_times(const ChainCoefficients& chain, const ConfigurationTrig& trig, const JointVector& v) {
  const JointMatrix m = link_frame_inertia(chain, trig);
  const JointVector w = link_rates(v);  // S·v
  JointVector mw;
  mw.noalias() = m * w;
  return transpose_s_times(mw);
}

JointVector coriolis_torque_Nm(const ChainCoefficients& chain, const ConfigurationTrig& trig,
                               const JointVector& theta_dot_rad_s) {
  const JointVector omega = link_rates(theta_dot_rad_s);
  const JointVector s = trig.pair.has_sines ? trig.pair.sin : pair_sines(trig.link);
  const JointMatrix& k = chain.k;
  // (C_φ·ω)_i = Σ_j k_ij·sin(φi − φj)·ω_j²; the diagonal terms vanish (sin 0 = 0).
  const JointVector w2 = omega.cwiseProduct(omega);
  const JointVector c_omega(k(0, 1) * s(0) * w2(1) + k(0, 2) * s(1) * w2(2),
                            k(1, 2) * s(2) * w2(2) - k(1, 0) * s(0) * w2(0),
                            -(k(2, 0) * s(1) * w2(0) + k(2, 1) * s(2) * w2(1)));
  return transpose_s_times(c_omega);
}

JointVector gravity_torque_Nm(const ChainCoefficients& chain, const ConfigurationTrig& trig) {
  JointVector g_phi;
  for (int i = 0; i < kJoints; ++i) {
    g_phi(i) = chain.gravity_m_s2 * chain.gravity_moment_kg_m(i) * trig.link.cos(i);
  }
  return transpose_s_times(g_phi);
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

JointVector forward_dynamics_rad_s2(const ExcavatorParameters& p, const ChainCoefficients& chain,
                                    const ConfigurationTrig& trig, const JointVector& theta_dot_rad_s,
                                    const JointVector& torque_Nm) {
  // D is formed for the solve; C only ever appears as C·θ̇.
  const JointVector rhs = torque_Nm - gravity_torque_Nm(chain, trig) - friction_torque_Nm(p, theta_dot_rad_s) -
                          coriolis_torque_Nm(chain, trig, theta_dot_rad_s);
  const JointMatrix d = inertia_matrix_D(chain, trig);
  // D is symmetric positive definite and well conditioned (below 3000 over the joint box): the
  // closed form loses nothing that matters and has the shortest chain of dependent operations.
  return solve_positive_definite_closed_form(d, rhs);
}

JointVector forward_dynamics_rad_s2(const ExcavatorParameters& p, const JointVector& theta_rad,
                                    const JointVector& theta_dot_rad_s, const JointVector& torque_Nm,
                                    double payload_kg) {
  return forward_dynamics_rad_s2(p, chain_coefficients(p, payload_kg),
                                 configuration_trig(theta_rad, PairSines::computed), theta_dot_rad_s, torque_Nm);
}

double kinetic_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad, const JointVector& theta_dot_rad_s,
                        double payload_kg) {
  const RigidBodyTerms t = rigid_body_terms(p, theta_rad, theta_dot_rad_s, payload_kg, CoriolisModel::neglected);
  return 0.5 * theta_dot_rad_s.dot(t.inertia_D * theta_dot_rad_s);
}

double potential_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad, double payload_kg) {
  const ChainCoefficients cc = chain_coefficients(p, payload_kg);
  const LinkAngleTrig link = link_angle_trig(theta_rad);
  // z of each centre of mass is a sum of link sines; grouping by absolute angle gives
  // V = g·Σ_i (Σ m·r)_i·sin(φ_i), whose θ-gradient is exactly G above.
  double v = 0.0;
  for (int i = 0; i < kJoints; ++i) v += cc.gravity_moment_kg_m(i) * link.sin(i);
  return p.gravity_m_s2 * v;
}

}  // namespace excavator::model
