#pragma once
/// The sines and cosines of one configuration of the boom/arm/bucket chain, computed once and
/// shared by everything evaluated at that configuration: the tip and wrist positions and the tip
/// Jacobian (kinematics.hpp), D, C and G (dynamics.hpp).
///
/// Two sets of angles appear in the model:
///   - the absolute link angles φ = (θ2, θ2+θ3, θ2+θ3+θ4) (docs/MODEL.md, Eq. (1)): every
///     position, the Jacobian and G use their sines and cosines;
///   - the pairwise differences φi − φj: D's entries use their cosines, C's their sines.
/// Only the link angles go through the C library (3 sincos calls per configuration). Everything
/// else follows by the angle-sum and angle-difference identities, two products and a sum each:
///   - the differences: cos(φi − φj) = cos φi·cos φj + sin φi·sin φj, and likewise the sines;
///   - the joint angles θ3 = φ3 − φ2 and θ4 = φ4 − φ3 (for the cylinders' pin angles,
///     hydraulic_cylinders.hpp) as the differences above;
///   - angles with a constant offset — the cylinders' pin angles θi + offset, the bucket's
///     cutting direction θ234 − attack offset — from the offsets' own sines and cosines, computed
///     once per machine (GeometryTrig).
/// Each identity rounds differently from a direct call, by a few units in the last place (a
/// relative 1e-15 or less of the model's terms; tests/model/test_configuration_trig.cpp bounds
/// it): a change of arithmetic, not of the model.
///
/// Cost: 3 sincos calls per configuration, 4 per machine. No allocation, no failure mode: a
/// non-finite θ gives non-finite entries.
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::model {

/// φ = (θ2, θ2+θ3, θ2+θ3+θ4) and their sines and cosines.
struct LinkAngleTrig {
  JointVector angle_rad = JointVector::Zero();
  JointVector cos = JointVector(1.0, 1.0, 1.0);
  JointVector sin = JointVector::Zero();
};

/// Whether the caller needs the differences' sines (C and the cylinders' pin angles do). The
/// identities give them for six products, so they are computed either way.
enum class PairSines { computed, omitted };

/// cos and sin of the differences φi − φj with i < j, in the order (0, 1), (0, 2), (1, 2).
/// Those with i > j follow by symmetry: cos(φj − φi) = cos(φi − φj), sin(φj − φi) = −sin(φi − φj).
/// (0, 1) is −θ3 and (1, 2) is −θ4.
struct LinkPairTrig {
  JointVector cos = JointVector(1.0, 1.0, 1.0);
  JointVector sin = JointVector::Zero();
  bool has_sines = false;  ///< always true from link_pair_trig()
};

/// Everything the model evaluates at one configuration needs.
struct ConfigurationTrig {
  LinkAngleTrig link;
  LinkPairTrig pair;
};

/// The constant angles of one machine that are added to a joint or link angle, with their
/// sines and cosines: the boom's and the arm's pin offsets and the bucket linkage's pin angle
/// (hydraulic_cylinders.hpp), and the bucket's attack offset (force_sensor_frame.hpp).
struct GeometryTrig {
  JointVector pin_offset_cos = JointVector(1.0, 1.0, 1.0);
  JointVector pin_offset_sin = JointVector::Zero();
  double attack_offset_cos = 1.0;
  double attack_offset_sin = 0.0;
};

/// The link angles of θ and their sines and cosines (3 sincos calls).
[[nodiscard]] LinkAngleTrig link_angle_trig(const JointVector& theta_rad);

/// The link angles' table of θ from that of a nearby configuration `near`, without the C
/// library: each φi is `near`'s angle turned by the small δi = φi(θ) − φi(near), whose sine
/// and cosine come from their Taylor series (to δ⁵ and δ⁶: the truncation is below 3e-18 for
/// |δ| ≤ kNearAngle_rad). For |δ| beyond it, it is link_angle_trig(θ). Used where θ is a small
/// step from a configuration whose table is known: the measured pose beside the desired one
/// (tracking errors stay below 1e-3 rad), an RK4 stage beside the step's start (h·θ̇ ≈ 1e-3
/// rad). Never chained: `near` must come from link_angle_trig(), so the error stays a few
/// units in the last place.
[[nodiscard]] LinkAngleTrig link_angle_trig_near(const LinkAngleTrig& near, const JointVector& theta_rad);

/// The largest |δ| link_angle_trig_near() turns by series, rad.
inline constexpr double kNearAngle_rad = 0.01;

/// The pairwise differences of `link`'s angles, by the identities (no libm call). The sines
/// are computed whatever `sines` says.
[[nodiscard]] LinkPairTrig link_pair_trig(const LinkAngleTrig& link, PairSines sines);

/// Both tables at θ.
[[nodiscard]] ConfigurationTrig configuration_trig(const JointVector& theta_rad, PairSines sines);

/// The machine's constant angles and their sines and cosines (4 sincos calls): computed once,
/// when the controller or the plant is built.
[[nodiscard]] GeometryTrig geometry_trig(const ExcavatorParameters& p);

}  // namespace excavator::model
