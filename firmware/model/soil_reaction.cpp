#include "firmware/model/soil_reaction.hpp"

#include <algorithm>
#include <cmath>

namespace excavator::model {
namespace {

// The slice of thickness h split at the layer interface: (part in top, part in lower).
struct LayerSplit {
  double top_m = 0.0;
  double lower_m = 0.0;
};

LayerSplit split_by_layer(const SoilProfile& soil, double depth_m) {
  if (soil.kind == SoilKind::bilayered) {
    return {std::min(depth_m, soil.interface_depth_m), std::max(depth_m - soil.interface_depth_m, 0.0)};
  }
  return {depth_m, 0.0};
}

}  // namespace

double cut_depth_m(const SoilProfile& soil, const PlaneVector& tip_m) {
  if (soil.kind == SoilKind::none) return 0.0;
  return std::max(soil.surface_z_m - tip_m.y(), 0.0);
}

void advance_cut(const SoilProfile& soil, const BucketCapacity& bucket, SoilCutState& state, const PlaneVector& tip_m) {
  if (!state.started) {
    state.started = true;
    state.last_tip_m = tip_m;
    return;
  }
  const double depth = cut_depth_m(soil, tip_m);
  const double dx = std::abs(tip_m.x() - state.last_tip_m.x());
  state.last_tip_m = tip_m;
  if (!(depth > 0.0) || !(dx > 0.0)) return;
  state.dragged_m += dx;
  const double room_m3 = std::max(bucket.volume_m3 - state.volume_m3, 0.0);
  const double slice_m3 = bucket.width_m * depth * dx;
  // Once full, the bucket pushes the prism of soil along but gains no more volume or mass.
  const double kept = slice_m3 > 0.0 ? std::min(room_m3 / slice_m3, 1.0) : 0.0;
  const LayerSplit split = split_by_layer(soil, depth);
  state.volume_m3 += kept * slice_m3;
  state.mass_kg +=
      kept * bucket.width_m * dx * (soil.top.density_kg_m3 * split.top_m + soil.lower.density_kg_m3 * split.lower_m);
}

ResistanceFrame resistance_frame(const PlaneVector& digging_direction) {
  ResistanceFrame frame;
  frame.resistance = -digging_direction;
  frame.normal = PlaneVector(-frame.resistance.y(), frame.resistance.x());
  return frame;
}

SoilReaction soil_reaction(const SoilProfile& soil, const BucketCapacity& bucket, double gravity_m_s2,
                           const SoilCutState& state, const PlaneVector& tip_m, const PlaneVector& digging_direction) {
  SoilReaction r;
  r.depth_m = cut_depth_m(soil, tip_m);
  if (!(r.depth_m > 0.0)) return r;  // no contact, no force (the soil in the bucket is its mass)
  const LayerSplit split = split_by_layer(soil, r.depth_m);
  const SoilLayer& at_tip = split.lower_m > 0.0 ? soil.lower : soil.top;
  const double b = bucket.width_m;
  const double cutting =
      b * (soil.top.cutting_resistance_N_m2 * split.top_m + soil.lower.cutting_resistance_N_m2 * split.lower_m);
  const double friction = at_tip.friction_coefficient * gravity_m_s2 * state.mass_kg;
  const double filling =
      (1.0 + state.volume_m3 / bucket.volume_m3) * b * state.dragged_m *
      (soil.top.filling_resistance_N_m3 * split.top_m + soil.lower.filling_resistance_N_m3 * split.lower_m);
  r.load_N = cutting + friction + filling;
  r.tangential_N = r.load_N * std::cos(soil.force_angle_rad);
  r.normal_N = -r.load_N * std::sin(soil.force_angle_rad);
  const ResistanceFrame frame = resistance_frame(digging_direction);
  r.force_on_tip_N = r.tangential_N * frame.resistance + r.normal_N * frame.normal;
  return r;
}

}  // namespace excavator::model
