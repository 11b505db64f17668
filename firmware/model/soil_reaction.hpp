#pragma once
/// Soil reaction on the bucket tip, Eq. (3) of the paper (after Alekseeva et al.):
///
///     F_load = k_s·b·h + μ·N + ε·(1 + V_s/V_b)·b·h·ΣΔx
///
/// h is the cut depth of the tip below the soil surface, ΣΔx the horizontal distance the tip has
/// moved while in soil, V_s = Σ b·h·Δx the volume cut so far (capped at the bucket volume V_b)
/// and N = g·(mass of that soil). The force acts `force_angle_rad` (0.1 rad in the paper) below
/// the line opposing the digging direction: F_t = F_load·cos(0.1) along it, F_n = −F_load·sin(0.1)
/// along its normal.
///
/// A layered soil integrates the depth-proportional terms over the layers the slice crosses
/// (k_s·h → Σ k_s,l·h_l and likewise ε·h); μ is that of the layer at the tip; the mass of the
/// cut soil sums each layer's density. All functions O(1), no allocation, no failure mode.
#include "firmware/model/joint_space.hpp"

namespace excavator::model {

struct SoilLayer {
  double cutting_resistance_N_m2 = 0.0;  ///< k_s
  double friction_coefficient = 0.0;     ///< μ
  double filling_resistance_N_m3 = 0.0;  ///< ε
  double density_kg_m3 = 0.0;            ///< ρ
};

enum class SoilKind { none, homogeneous, bilayered };

struct SoilProfile {
  SoilKind kind = SoilKind::none;
  double surface_z_m = 0.0;
  SoilLayer top;                   ///< the whole soil when homogeneous
  SoilLayer lower;                 ///< below `interface_depth_m` when bilayered
  double interface_depth_m = 0.0;  ///< depth below the surface where `lower` begins
  double force_angle_rad = 0.0;    ///< 0.1 rad in the paper
};

struct BucketCapacity {
  double width_m = 0.0;    ///< b
  double volume_m3 = 0.0;  ///< V_b
};

/// What the bucket has cut so far; starts empty.
struct SoilCutState {
  bool started = false;
  PlaneVector last_tip_m = PlaneVector::Zero();
  double dragged_m = 0.0;  ///< ΣΔx while in soil
  double volume_m3 = 0.0;  ///< V_s
  double mass_kg = 0.0;    ///< soil carried in the bucket
};

struct SoilReaction {
  double depth_m = 0.0;                              ///< h
  double load_N = 0.0;                               ///< F_load
  double tangential_N = 0.0;                         ///< F_t = F_load·cos(angle)
  double normal_N = 0.0;                             ///< F_n = −F_load·sin(angle)
  PlaneVector force_on_tip_N = PlaneVector::Zero();  ///< base frame
};

/// Depth of the tip below the surface (0 above it), m.
[[nodiscard]] double cut_depth_m(const SoilProfile& soil, const PlaneVector& tip_m);

/// Moves the tip to `tip_m`: accumulates ΣΔx, V_s and the soil mass while the tip is in soil.
void advance_cut(const SoilProfile& soil, const BucketCapacity& bucket, SoilCutState& state, const PlaneVector& tip_m);

/// Eq. (3) at `tip_m` for the given cut state. `digging_direction` is the unit vector the tip
/// moves along; the force opposes it, turned `force_angle_rad` towards the normal's negative side
/// (downwards for a stroke towards the machine).
[[nodiscard]] SoilReaction soil_reaction(const SoilProfile& soil, const BucketCapacity& bucket, double gravity_m_s2,
                                         const SoilCutState& state, const PlaneVector& tip_m,
                                         const PlaneVector& digging_direction);

/// The frame of Eq. (3)'s components for a digging direction: r = −direction (resistance axis,
/// F_t), n = r turned +90° (F_n).
struct ResistanceFrame {
  PlaneVector resistance = PlaneVector(1.0, 0.0);
  PlaneVector normal = PlaneVector(0.0, 1.0);
};
[[nodiscard]] ResistanceFrame resistance_frame(const PlaneVector& digging_direction);

}  // namespace excavator::model
