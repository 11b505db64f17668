#pragma once
/// Lagrangian dynamics of the boom/arm/bucket chain, Eq. (2) of the paper restricted to the
/// X0Z0 plane with θ1 fixed:
///
///     D(θ)·θ̈ + C(θ, θ̇)·θ̇ + G(θ) + β·θ̇ = τ
///
/// Each link is a rigid body with its centre of mass on the line between its joints. The soil
/// in the bucket is a point mass at the bucket's centre of mass (so it adds to the bucket's mass
/// and leaves its inertia about the centre of mass unchanged).
///
/// C is built from the Christoffel symbols of D, so Ḋ − 2C is skew-symmetric (tests prove it).
/// The functions that take a ConfigurationTrig (configuration_trig.hpp) compute the same bits
/// as those taking θ from the sines and cosines computed once for that configuration, so the
/// kinematics, D, C and G at one pose call the C library's trigonometry once.
/// All functions: O(1), no allocation, no failure mode (finite inputs give finite outputs).
#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::model {

/// The paper's reduced model drops the Coriolis and centripetal terms (C ≡ 0), arguing the
/// excavator moves slowly; the switch selects it for the controller's nominal model.
enum class CoriolisModel { full, neglected };

/// The differences' sines are needed for C only: what to ask configuration_trig() for.
[[nodiscard]] constexpr PairSines pair_sines_for(CoriolisModel coriolis) {
  return coriolis == CoriolisModel::full ? PairSines::computed : PairSines::omitted;
}

struct RigidBodyTerms {
  JointMatrix inertia_D = JointMatrix::Zero();   ///< kg·m², symmetric positive definite
  JointMatrix coriolis_C = JointMatrix::Zero();  ///< kg·m²/s; C·θ̇ is the velocity torque
  JointVector gravity_G_Nm = JointVector::Zero();
};

/// D, C and G at one state. `payload_kg` is the soil carried in the bucket.
[[nodiscard]] RigidBodyTerms rigid_body_terms(const ExcavatorParameters& p, const JointVector& theta_rad,
                                              const JointVector& theta_dot_rad_s, double payload_kg,
                                              CoriolisModel coriolis = CoriolisModel::full);

/// The mass–length products of the chain carrying `payload_kg`: what D, C and G need besides
/// the configuration. They change only with the payload, so a caller evaluating several poses
/// with one payload computes them once.
struct ChainCoefficients {
  JointMatrix k = JointMatrix::Zero();                    ///< M_ij = k_ij·cos(φi − φj), kg·m²
  JointVector gravity_moment_kg_m = JointVector::Zero();  ///< Σ m·r along each absolute link
  double gravity_m_s2 = 0.0;
};
[[nodiscard]] ChainCoefficients chain_coefficients(const ExcavatorParameters& p, double payload_kg);

/// D, C and G from the chain's coefficients and the table of θ: bit for bit the θ-taking
/// version. A table without the differences' sines (`trig.pair.has_sines` false) serves the
/// reduced model as it is; with `coriolis == full` the sines are then computed here (the same
/// values, 3 more sincos calls).
[[nodiscard]] RigidBodyTerms rigid_body_terms(const ChainCoefficients& chain, const ConfigurationTrig& trig,
                                              const JointVector& theta_dot_rad_s,
                                              CoriolisModel coriolis = CoriolisModel::full);

/// D alone (the differences' cosines suffice): bit for bit rigid_body_terms(…).inertia_D.
[[nodiscard]] JointMatrix inertia_matrix_D(const ChainCoefficients& chain, const ConfigurationTrig& trig);

/// The three products the computed-torque law needs, each without forming its matrix: through
/// the chain's structure D·v = Sᵀ·(M·(S·v)), C·θ̇ = Sᵀ·(C_φ·ω) with ω = S·θ̇, G = Sᵀ·G_φ, so
/// the congruences Sᵀ·M·S and Sᵀ·C_φ·S (36 additions each) are never summed. They agree with
/// the products of rigid_body_terms()' matrices within a few units in the last place (a
/// different order of the same sums). C's sines are computed when the table lacks them.
[[nodiscard]] JointVector inertia_times(const ChainCoefficients& chain, const ConfigurationTrig& trig,
                                        const JointVector& v);
[[nodiscard]] JointVector coriolis_torque_Nm(const ChainCoefficients& chain, const ConfigurationTrig& trig,
                                             const JointVector& theta_dot_rad_s);
[[nodiscard]] JointVector gravity_torque_Nm(const ChainCoefficients& chain, const ConfigurationTrig& trig);

/// β·θ̇, N·m.
[[nodiscard]] JointVector friction_torque_Nm(const ExcavatorParameters& p, const JointVector& theta_dot_rad_s);

/// Inverse dynamics: the joint torque that gives θ̈ at (θ, θ̇) with no external force, N·m.
[[nodiscard]] JointVector inverse_dynamics_Nm(const ExcavatorParameters& p, const JointVector& theta_rad,
                                              const JointVector& theta_dot_rad_s, const JointVector& theta_ddot_rad_s2,
                                              double payload_kg, CoriolisModel coriolis = CoriolisModel::full);

/// Forward dynamics: θ̈ under joint torque τ (all non-inertial terms already included in τ's
/// complement: θ̈ = D⁻¹(τ − C·θ̇ − G − β·θ̇)), rad/s².
[[nodiscard]] JointVector forward_dynamics_rad_s2(const ExcavatorParameters& p, const JointVector& theta_rad,
                                                  const JointVector& theta_dot_rad_s, const JointVector& torque_Nm,
                                                  double payload_kg);

/// The same from the chain's coefficients and the table of θ. D⁻¹ is applied in closed form
/// (positive_definite_solve.hpp), within cond(D)·ε of the LLT solve.
[[nodiscard]] JointVector forward_dynamics_rad_s2(const ExcavatorParameters& p, const ChainCoefficients& chain,
                                                  const ConfigurationTrig& trig, const JointVector& theta_dot_rad_s,
                                                  const JointVector& torque_Nm);

/// ½·θ̇ᵀ·D·θ̇, J.
[[nodiscard]] double kinetic_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad,
                                      const JointVector& theta_dot_rad_s, double payload_kg);

/// Σ mᵢ·g·zᵢ of the centres of mass (zero at the base frame's height), J. G = ∂V/∂θ.
[[nodiscard]] double potential_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad, double payload_kg);

}  // namespace excavator::model
