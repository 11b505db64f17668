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
/// All functions: O(1), no allocation, no failure mode (finite inputs give finite outputs).
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::model {

/// The paper's reduced model drops the Coriolis and centripetal terms (C ≡ 0), arguing the
/// excavator moves slowly; the switch selects it for the controller's nominal model.
enum class CoriolisModel { full, neglected };

struct RigidBodyTerms {
  JointMatrix inertia_D = JointMatrix::Zero();   ///< kg·m², symmetric positive definite
  JointMatrix coriolis_C = JointMatrix::Zero();  ///< kg·m²/s; C·θ̇ is the velocity torque
  JointVector gravity_G_Nm = JointVector::Zero();
};

/// D, C and G at one state. `payload_kg` is the soil carried in the bucket.
RigidBodyTerms rigid_body_terms(const ExcavatorParameters& p, const JointVector& theta_rad,
                                const JointVector& theta_dot_rad_s, double payload_kg,
                                CoriolisModel coriolis = CoriolisModel::full);

/// β·θ̇, N·m.
JointVector friction_torque_Nm(const ExcavatorParameters& p, const JointVector& theta_dot_rad_s);

/// Inverse dynamics: the joint torque that gives θ̈ at (θ, θ̇) with no external force, N·m.
JointVector inverse_dynamics_Nm(const ExcavatorParameters& p, const JointVector& theta_rad,
                                const JointVector& theta_dot_rad_s, const JointVector& theta_ddot_rad_s2,
                                double payload_kg, CoriolisModel coriolis = CoriolisModel::full);

/// Forward dynamics: θ̈ under joint torque τ (all non-inertial terms already included in τ's
/// complement: θ̈ = D⁻¹(τ − C·θ̇ − G − β·θ̇)), rad/s².
JointVector forward_dynamics_rad_s2(const ExcavatorParameters& p, const JointVector& theta_rad,
                                    const JointVector& theta_dot_rad_s, const JointVector& torque_Nm,
                                    double payload_kg);

/// ½·θ̇ᵀ·D·θ̇, J.
double kinetic_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad,
                        const JointVector& theta_dot_rad_s, double payload_kg);

/// Σ mᵢ·g·zᵢ of the centres of mass (zero at the base frame's height), J. G = ∂V/∂θ.
double potential_energy_J(const ExcavatorParameters& p, const JointVector& theta_rad, double payload_kg);

}  // namespace excavator::model
