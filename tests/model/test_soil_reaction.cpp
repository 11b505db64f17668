// Soil reaction, Eq. (3) of the paper, F_load = k_s·b·h + μ·N + ε·(1 + Vs/Vb)·b·h·ΣΔx, with
// the reference silty clay (k_s = 1.2e5 N/m², μ = 0.4, ε = 6.0e4 N/m³, ρ = 1800 kg/m³), its lower
// layer (2.4e5, 0.5, 9.0e4, 1900) below 0.20 m, a 1.0 m wide 0.9 m³ bucket and the surface at
// z = −1.50 m. Each term is checked alone and hand-computed.
#include <cmath>
#include <gtest/gtest.h>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/model/soil_reaction.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::reference_configuration;
using testing::reference_excavator;

constexpr double kSurface_m = -1.50;
constexpr double kGravity_m_s2 = 9.81;

SoilProfile soil(config::Scenario scenario) { return config::plant_soil(reference_configuration().soil, scenario); }
SoilProfile homogeneous() { return soil(config::Scenario::homogeneous); }
SoilProfile bilayered() { return soil(config::Scenario::bilayered); }

BucketCapacity bucket() { return {reference_excavator().bucket_width_m, reference_excavator().bucket_volume_m3}; }

const PlaneVector kTowardsTheMachine(-1.0, 0.0);

/// A cut state with the given history (as advance_cut would leave it).
SoilCutState cut_with(double dragged_m, double volume_m3, double mass_kg) {
  SoilCutState s;
  s.started = true;
  s.dragged_m = dragged_m;
  s.volume_m3 = volume_m3;
  s.mass_kg = mass_kg;
  return s;
}

double load_N(const SoilProfile& profile, const SoilCutState& state, double depth_m) {
  return soil_reaction(profile, bucket(), kGravity_m_s2, state, PlaneVector(5.0, kSurface_m - depth_m),
                       kTowardsTheMachine)
      .load_N;
}

TEST(SoilReaction, ReferenceSoilAndBucketAreIssueTwos) {
  const SoilProfile s = bilayered();
  EXPECT_EQ(s.surface_z_m, kSurface_m);
  EXPECT_EQ(s.force_angle_rad, 0.1);
  EXPECT_EQ(s.interface_depth_m, 0.20);
  EXPECT_EQ(s.top.cutting_resistance_N_m2, 1.2e5);
  EXPECT_EQ(s.top.friction_coefficient, 0.4);
  EXPECT_EQ(s.top.filling_resistance_N_m3, 6.0e4);
  EXPECT_EQ(s.top.density_kg_m3, 1800.0);
  EXPECT_EQ(s.lower.cutting_resistance_N_m2, 2.4e5);
  EXPECT_EQ(s.lower.friction_coefficient, 0.5);
  EXPECT_EQ(s.lower.filling_resistance_N_m3, 9.0e4);
  EXPECT_EQ(s.lower.density_kg_m3, 1900.0);
  EXPECT_EQ(bucket().width_m, 1.0);
  EXPECT_EQ(bucket().volume_m3, 0.9);
}

// ---- No contact ----

TEST(SoilReaction, TipAboveOrOnTheSurfaceFeelsNoForceEvenWithSoilInTheBucket) {
  const SoilCutState full = cut_with(2.0, 0.9, 1620.0);
  for (const double z : {kSurface_m + 0.10, kSurface_m}) {
    const SoilReaction r =
        soil_reaction(homogeneous(), bucket(), kGravity_m_s2, full, PlaneVector(5.0, z), kTowardsTheMachine);
    EXPECT_EQ(r.depth_m, 0.0) << "z = " << z;
    EXPECT_EQ(r.load_N, 0.0) << "z = " << z;
    EXPECT_EQ(r.tangential_N, 0.0);
    EXPECT_EQ(r.normal_N, 0.0);
    EXPECT_EQ(r.force_on_tip_N, PlaneVector::Zero());
  }
}

TEST(SoilReaction, FreeMotionProfileHasNoSoilAtAnyDepth) {
  const SoilProfile none = soil(config::Scenario::free);
  ASSERT_EQ(none.kind, SoilKind::none);
  const SoilReaction r = soil_reaction(none, bucket(), kGravity_m_s2, cut_with(1.0, 0.3, 540.0), PlaneVector(5.0, -2.5),
                                       kTowardsTheMachine);
  EXPECT_EQ(r.load_N, 0.0);
  EXPECT_EQ(r.force_on_tip_N, PlaneVector::Zero());
  EXPECT_EQ(cut_depth_m(none, PlaneVector(5.0, -2.5)), 0.0);
}

TEST(SoilReaction, CutDepthIsTheTipsDistanceBelowTheSurface) {
  EXPECT_NEAR(cut_depth_m(homogeneous(), PlaneVector(5.0, -1.80)), 0.30, 1e-12);
  EXPECT_EQ(cut_depth_m(homogeneous(), PlaneVector(5.0, -1.20)), 0.0);
}

// ---- Each term of Eq. (3) ----

TEST(SoilReaction, CuttingTermAloneIsKsTimesWidthTimesDepth) {
  // A fresh cut (no drag, nothing in the bucket): only k_s·b·h = 1.2e5·1.0·0.10 = 12 000 N.
  EXPECT_NEAR(load_N(homogeneous(), cut_with(0.0, 0.0, 0.0), 0.10), 12000.0, 1e-6);
  EXPECT_NEAR(load_N(homogeneous(), cut_with(0.0, 0.0, 0.0), 0.25), 30000.0, 1e-6);
}

TEST(SoilReaction, FrictionTermIsMuTimesTheWeightOfTheSoilInTheBucket) {
  // 250 kg of soil: μ·N = 0.4·9.81·250 = 981 N on top of the cutting term.
  const double with_soil = load_N(homogeneous(), cut_with(0.0, 0.0, 250.0), 0.10);
  const double without = load_N(homogeneous(), cut_with(0.0, 0.0, 0.0), 0.10);
  EXPECT_NEAR(with_soil - without, 981.0, 1e-6);
  EXPECT_NEAR(with_soil, 12981.0, 1e-6);
}

TEST(SoilReaction, FillingTermIsEpsilonTimesTheFillFactorTimesTheDraggedPrism) {
  // ε·(1 + Vs/Vb)·b·h·ΣΔx = 6.0e4·(1 + 0.3/0.9)·1.0·0.10·0.5 = 4 000 N.
  const double filling = load_N(homogeneous(), cut_with(0.5, 0.3, 0.0), 0.10) - 12000.0;
  EXPECT_NEAR(filling, 4000.0, 1e-6);
  // An empty bucket has fill factor 1: 6.0e4·1·1.0·0.10·0.5 = 3 000 N.
  EXPECT_NEAR(load_N(homogeneous(), cut_with(0.5, 0.0, 0.0), 0.10) - 12000.0, 3000.0, 1e-6);
}

TEST(SoilReaction, AllThreeTermsAdd) {
  EXPECT_NEAR(load_N(homogeneous(), cut_with(0.5, 0.3, 250.0), 0.10), 12000.0 + 981.0 + 4000.0, 1e-6);
}

// ---- The cut: ΣΔx, Vs and the soil mass ----

TEST(SoilCut, FirstCallOnlyRemembersTheTip) {
  SoilCutState s;
  advance_cut(homogeneous(), bucket(), s, PlaneVector(6.0, -1.6));
  EXPECT_TRUE(s.started);
  EXPECT_EQ(s.dragged_m, 0.0);
  EXPECT_EQ(s.volume_m3, 0.0);
  EXPECT_EQ(s.mass_kg, 0.0);
}

TEST(SoilCut, DraggingAtConstantDepthAccumulatesTheSlicesOfSoil) {
  // Ten 0.1 m steps at h = 0.10 m: ΣΔx = 1.0 m, Vs = b·h·ΣΔx = 0.10 m³, mass = ρ·Vs = 180 kg.
  SoilCutState s;
  advance_cut(homogeneous(), bucket(), s, PlaneVector(6.0, -1.6));
  for (int k = 1; k <= 10; ++k) advance_cut(homogeneous(), bucket(), s, PlaneVector(6.0 - 0.1 * k, -1.6));
  EXPECT_NEAR(s.dragged_m, 1.0, 1e-12);
  EXPECT_NEAR(s.volume_m3, 0.10, 1e-12);
  EXPECT_NEAR(s.mass_kg, 180.0, 1e-9);
  // Eq. (3) for that state at the same depth: 12 000 + 0.4·9.81·180 + 6e4·(1 + 0.1/0.9)·0.1·1.0.
  EXPECT_NEAR(load_N(homogeneous(), s, 0.10), 12000.0 + 706.32 + 6000.0 * (1.0 + 0.1 / 0.9), 1e-6);
}

TEST(SoilCut, MotionAboveTheSurfaceOrStraightDownCutsNothing) {
  SoilCutState s;
  advance_cut(homogeneous(), bucket(), s, PlaneVector(6.0, -1.0));
  advance_cut(homogeneous(), bucket(), s, PlaneVector(5.5, -1.2));  // in the air
  advance_cut(homogeneous(), bucket(), s, PlaneVector(5.5, -1.7));  // plunging vertically: Δx = 0
  EXPECT_EQ(s.dragged_m, 0.0);
  EXPECT_EQ(s.volume_m3, 0.0);
  EXPECT_EQ(s.mass_kg, 0.0);
}

TEST(SoilCut, VolumeIsCappedAtTheBucketVolumeWhileTheDragGoesOn) {
  // h = 0.5 m, Δx = 0.5 m: 0.25 m³ a slice. The fourth slice overflows 0.9 m³ and only 0.15 m³
  // of it is kept; from then on the bucket pushes the prism but carries no more.
  SoilCutState s;
  advance_cut(homogeneous(), bucket(), s, PlaneVector(6.0, -2.0));
  for (int k = 1; k <= 5; ++k) advance_cut(homogeneous(), bucket(), s, PlaneVector(6.0 - 0.5 * k, -2.0));
  EXPECT_NEAR(s.volume_m3, 0.9, 1e-12);
  EXPECT_NEAR(s.mass_kg, 1800.0 * 0.9, 1e-9);
  EXPECT_NEAR(s.dragged_m, 2.5, 1e-12);
  // Full bucket: fill factor 1 + Vs/Vb = 2.
  const double filling = load_N(homogeneous(), s, 0.5) - 1.2e5 * 0.5 - 0.4 * 9.81 * 1620.0;
  EXPECT_NEAR(filling, 6.0e4 * 2.0 * 0.5 * 2.5, 1e-6);
}

// ---- Bilayered soil ----

TEST(SoilReaction, BilayerAboveTheInterfaceIsTheTopLayerAlone) {
  const SoilCutState s = cut_with(0.8, 0.2, 300.0);
  EXPECT_NEAR(load_N(bilayered(), s, 0.15), load_N(homogeneous(), s, 0.15), 1e-9);
  EXPECT_NEAR(load_N(bilayered(), s, 0.199), load_N(homogeneous(), s, 0.199), 1e-9);  // just above it
}

TEST(SoilReaction, BilayerBelowTheInterfaceSplitsTheSliceAt20cm) {
  // h = 0.30 m: 0.20 m of silty clay over 0.10 m of the lower layer, μ of the lower layer at the tip.
  //   cutting:  1.0·(1.2e5·0.20 + 2.4e5·0.10)                 = 48 000 N
  //   friction: 0.5·9.81·100                                 =    490.5 N
  //   filling:  (1 + 0.45/0.9)·1.0·1.0·(6e4·0.20 + 9e4·0.10)  = 31 500 N
  EXPECT_NEAR(load_N(bilayered(), cut_with(0.0, 0.0, 0.0), 0.30), 48000.0, 1e-6);
  EXPECT_NEAR(load_N(bilayered(), cut_with(0.0, 0.0, 100.0), 0.30), 48000.0 + 490.5, 1e-6);
  EXPECT_NEAR(load_N(bilayered(), cut_with(1.0, 0.45, 100.0), 0.30), 48000.0 + 490.5 + 31500.0, 1e-6);
}

TEST(SoilCut, BilayerSliceCarriesEachLayersDensity) {
  // One 0.1 m step at h = 0.30 m: 0.03 m³, of which 0.02 m³ at 1800 and 0.01 m³ at 1900 kg/m³.
  SoilCutState s;
  advance_cut(bilayered(), bucket(), s, PlaneVector(6.0, -1.8));
  advance_cut(bilayered(), bucket(), s, PlaneVector(5.9, -1.8));
  EXPECT_NEAR(s.volume_m3, 0.03, 1e-12);
  EXPECT_NEAR(s.mass_kg, 0.02 * 1800.0 + 0.01 * 1900.0, 1e-9);
}

// ---- Direction ----

TEST(SoilReaction, ForceActsPointOneRadianBelowTheLineOpposingTheDig) {
  // Dragging towards the machine (−x): the soil pushes the tip back (+x) and 0.1 rad downwards.
  const SoilReaction r = soil_reaction(homogeneous(), bucket(), kGravity_m_s2, cut_with(0.0, 0.0, 0.0),
                                       PlaneVector(5.0, -1.6), kTowardsTheMachine);
  ASSERT_NEAR(r.load_N, 12000.0, 1e-6);
  EXPECT_NEAR(r.tangential_N, 12000.0 * std::cos(0.1), 1e-6);
  EXPECT_NEAR(r.normal_N, -12000.0 * std::sin(0.1), 1e-6);
  EXPECT_NEAR(r.force_on_tip_N.x(), 12000.0 * std::cos(0.1), 1e-6);
  EXPECT_NEAR(r.force_on_tip_N.y(), -12000.0 * std::sin(0.1), 1e-6);
}

TEST(SoilReaction, ForceDirectionFollowsAnyDiggingDirection) {
  for (const double dig_angle : {-2.8, -2.0, 3.0, 2.4}) {
    const PlaneVector direction(std::cos(dig_angle), std::sin(dig_angle));
    const SoilReaction r = soil_reaction(homogeneous(), bucket(), kGravity_m_s2, cut_with(0.3, 0.1, 50.0),
                                         PlaneVector(5.0, -1.7), direction);
    const PlaneVector resistance = -direction;
    const PlaneVector f = r.force_on_tip_N;
    EXPECT_NEAR(f.norm(), r.load_N, 1e-9 * r.load_N);
    EXPECT_NEAR(f.dot(resistance), r.load_N * std::cos(0.1), 1e-9 * r.load_N) << "dig angle " << dig_angle;
    // resistance × f < 0: f is the resistance turned clockwise by 0.1 rad.
    EXPECT_NEAR(resistance.x() * f.y() - resistance.y() * f.x(), -r.load_N * std::sin(0.1), 1e-9 * r.load_N);
  }
}

TEST(SoilReaction, ResistanceFrameOpposesTheDigWithItsNormalTurnedPlusNinetyDegrees) {
  const ResistanceFrame frame = resistance_frame(PlaneVector(-0.6, -0.8));
  EXPECT_NEAR(frame.resistance.x(), 0.6, 1e-15);
  EXPECT_NEAR(frame.resistance.y(), 0.8, 1e-15);
  EXPECT_NEAR(frame.normal.x(), -0.8, 1e-15);
  EXPECT_NEAR(frame.normal.y(), 0.6, 1e-15);
}

}  // namespace
}  // namespace excavator::model
