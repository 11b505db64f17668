#pragma once
/// The sines and cosines of one configuration of the boom/arm/bucket chain, computed once and
/// shared by everything evaluated at that configuration: the tip and wrist positions and the tip
/// Jacobian (kinematics.hpp), D, C and G (dynamics.hpp).
///
/// Two sets of angles appear in the model:
///   - the absolute link angles φ = (θ2, θ2+θ3, θ2+θ3+θ4) (docs/MODEL.md, Eq. (1)): every
///     position, the Jacobian and G use their sines and cosines;
///   - the pairwise differences φi − φj: D's entries use their cosines, C's their sines.
/// Each is computed with the very expression the θ-taking functions use (φ3 = θ2 + θ3, then
/// φ4 = φ3 + θ4; φi − φj by one subtraction), so a result computed from a shared table is bit
/// for bit the one computed from θ. The differences are not expanded with the angle-sum
/// identities, which would round differently. The cylinders' moment arms Γ use other angles
/// (θi plus a pin offset, hydraulic_cylinders.hpp) and are not part of this table.
///
/// Cost: 3 sincos calls for the link angles, 3 more for the differences (3 cos calls when the
/// differences' sines are not wanted). No allocation, no failure mode: a non-finite θ gives
/// non-finite entries, as the θ-taking functions do.
#include "firmware/model/joint_space.hpp"

namespace excavator::model {

/// φ = (θ2, θ2+θ3, θ2+θ3+θ4) and their sines and cosines.
struct LinkAngleTrig {
  JointVector angle_rad = JointVector::Zero();
  JointVector cos = JointVector(1.0, 1.0, 1.0);
  JointVector sin = JointVector::Zero();
};

/// Whether the differences' sines are computed: only C needs them.
enum class PairSines { computed, omitted };

/// cos and sin of the differences φi − φj with i < j, in the order (0, 1), (0, 2), (1, 2).
/// Those with i > j follow by symmetry: cos(φj − φi) = cos(φi − φj) and
/// sin(φj − φi) = −sin(φi − φj) exactly, since IEEE subtraction is antisymmetric and the C
/// library's cosine and sine are even and odd in the sign of their argument
/// (tests/model/test_configuration_trig.cpp checks it against the direct call).
struct LinkPairTrig {
  JointVector cos = JointVector(1.0, 1.0, 1.0);
  JointVector sin = JointVector::Zero();  ///< zero unless `has_sines`
  bool has_sines = false;
};

/// Everything the model evaluates at one configuration needs.
struct ConfigurationTrig {
  LinkAngleTrig link;
  LinkPairTrig pair;
};

/// The link angles of θ and their sines and cosines.
[[nodiscard]] LinkAngleTrig link_angle_trig(const JointVector& theta_rad);

/// The pairwise differences of `link`'s angles; their sines only when `sines` is `computed`.
[[nodiscard]] LinkPairTrig link_pair_trig(const LinkAngleTrig& link, PairSines sines);

/// Both tables at θ.
[[nodiscard]] ConfigurationTrig configuration_trig(const JointVector& theta_rad, PairSines sines);

}  // namespace excavator::model
