#pragma once
/// Hydraulic-cylinder pin geometry: cylinder lengths L(θ), the moment-arm matrix Γ(θ) of
/// Eq. (2) (τ = Γ·F, Γ_ii = dL_i/dθ_i by virtual work), and the force limits that the system
/// pressure and the bore/rod sizes impose.
///
/// Boom and arm cylinders are levers (law of cosines); the bucket cylinder drives a four-bar
/// linkage (see BucketLinkageGeometry). All functions: O(1), no allocation; a linkage that
/// cannot assemble is a status, never a NaN.
#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::model {

struct CylinderForceLimits {
  CylinderForces push_N = CylinderForces::Zero();  ///< largest extending force (piston side), > 0
  CylinderForces pull_N = CylinderForces::Zero();  ///< largest retracting force (annulus side), > 0
};

[[nodiscard]] CylinderForceLimits cylinder_force_limits(const HydraulicParameters& h);

/// Clamps each force to [−pull, +push]; returns the number of cylinders that were clamped.
int saturate_cylinder_forces(const CylinderForceLimits& limits, CylinderForces& forces_N);

struct CylinderState {
  bool assembled = false;  ///< false: the bucket four-bar cannot close at this θ4
  CylinderForces length_m = CylinderForces::Zero();
  JointVector moment_arm_m = JointVector::Zero();  ///< diagonal of Γ: dL_i/dθ_i
};

/// Lengths and moment arms at one configuration.
[[nodiscard]] CylinderState cylinder_state(const HydraulicParameters& h, const JointVector& theta_rad);

/// cos and sin of the three pin angles: θ2 + boom offset, θ3 + arm offset (lever cylinders),
/// θ4 + bucket pin angle (the bucket linkage's pin K).
struct PinAngleTrig {
  JointVector cos = JointVector(1.0, 1.0, 1.0);
  JointVector sin = JointVector::Zero();
};

/// The pin angles of θ through the C library (3 sincos calls): what cylinder_state(h, θ) uses.
[[nodiscard]] PinAngleTrig pin_angle_trig(const HydraulicParameters& h, const JointVector& theta_rad);

/// The same from a configuration's table and the machine's offsets by the angle-sum identities
/// (no libm call): within a few units in the last place of the direct call.
[[nodiscard]] PinAngleTrig pin_angle_trig(const GeometryTrig& geometry, const ConfigurationTrig& trig);

/// Lengths and moment arms from the pin angles' sines and cosines.
[[nodiscard]] CylinderState cylinder_state(const HydraulicParameters& h, const PinAngleTrig& pins);

/// Γ(θ) as a diagonal matrix (each cylinder turns one joint). Zero where not assembled.
[[nodiscard]] JointMatrix moment_arm_matrix_Gamma(const HydraulicParameters& h, const JointVector& theta_rad);

}  // namespace excavator::model
