#pragma once
/// The physical description of one excavator (the controller's nominal model or the plant's
/// "true" machine). Plain data: values come from the configuration file (config/default.toml
/// documents each with its unit and source); nothing here has a default in code.
#include <array>

#include "firmware/model/joint_space.hpp"

namespace excavator::model {

/// One rigid link of the planar chain.
struct LinkParameters {
  double length_m = 0.0;  ///< joint axis to next joint axis (a2, a3, a4: bucket tip)
  double mass_kg = 0.0;
  double com_from_joint_m = 0.0;  ///< centre of mass on the line joint → next joint
  double inertia_about_com_kg_m2 = 0.0;
};

/// A cylinder acting directly between two bodies that turn about one joint (boom, arm).
/// Pin A sits on the proximal body at radius `base_pin_radius_m` from the joint, pin B on the
/// distal body at `rod_pin_radius_m`; `pin_angle_offset_rad` is the angle between the two pin
/// rays when the joint angle is zero, so L(θ)² = ra² + rb² − 2·ra·rb·cos(θ + offset).
struct LeverCylinderGeometry {
  double base_pin_radius_m = 0.0;
  double rod_pin_radius_m = 0.0;
  double pin_angle_offset_rad = 0.0;
};

/// The bucket's four-bar linkage, in the arm frame whose origin is joint 4 and whose x axis runs
/// along the arm from joint 3 to joint 4 (z is x turned +90°). A single lever cannot turn the
/// bucket through its 3.3 rad range with dL/dθ ≠ 0, which is why real excavators use this linkage.
/// Bucket pin K: radius `bucket_pin_radius_m` at angle θ4 + `bucket_pin_angle_rad`.
/// Rocker ("side link") pivots on the arm at `rocker_pivot_m` with length `rocker_length_m` to H;
/// the coupler H–K has `coupler_length_m`; the cylinder runs from `cylinder_base_m` (on the arm)
/// to H. `assembly_branch` (+1/−1) picks which of the two circle intersections H is.
struct BucketLinkageGeometry {
  double bucket_pin_radius_m = 0.0;
  double bucket_pin_angle_rad = 0.0;
  PlaneVector rocker_pivot_m = PlaneVector::Zero();
  double rocker_length_m = 0.0;
  double coupler_length_m = 0.0;
  PlaneVector cylinder_base_m = PlaneVector::Zero();
  double assembly_branch = 1.0;
};

/// Bore/rod and count of one actuator group; the force limits follow from the system pressure.
struct CylinderSizing {
  int count = 1;
  double bore_m = 0.0;
  double rod_m = 0.0;
};

struct HydraulicParameters {
  double system_pressure_Pa = 0.0;
  CylinderSizing boom;
  CylinderSizing arm;
  CylinderSizing bucket;
  LeverCylinderGeometry boom_geometry;
  LeverCylinderGeometry arm_geometry;
  BucketLinkageGeometry bucket_linkage;
};

struct JointLimits {
  JointVector lower_rad = JointVector::Zero();
  JointVector upper_rad = JointVector::Zero();
};

struct ExcavatorParameters {
  double swing_offset_a1_m = 0.0;  ///< boom foot from the swing axis, along x0
  double gravity_m_s2 = 0.0;
  LinkParameters boom;
  LinkParameters arm;
  LinkParameters bucket;
  JointVector viscous_friction_Nms_rad = JointVector::Zero();  ///< diagonal of β
  JointLimits joint_limits;
  HydraulicParameters hydraulics;
  /// Angle from the bucket's cutting direction up to the bucket line θ234 (joint 4 → tip). The
  /// soil resists along the cutting direction; the planner sets θ234 = path tangent + this
  /// offset so the bucket cuts along its path, and the force sensor is aligned with it.
  double bucket_attack_offset_rad = 0.0;
  double bucket_width_m = 0.0;    ///< b in Eq. (3)
  double bucket_volume_m3 = 0.0;  ///< V_b in Eq. (3)
};

}  // namespace excavator::model
