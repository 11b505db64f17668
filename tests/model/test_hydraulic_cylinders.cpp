// Hydraulic cylinders of the default excavator: Γ(θ) = diag(dLᵢ/dθᵢ) against finite differences
// of the cylinder lengths, Γ invertible over the whole joint box, the force limits of the reference
// bores and rods at 350 bar, and saturation at those limits.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <string>

#include "firmware/model/hydraulic_cylinders.hpp"
#include "tests/model/record_measurement.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::record_measurement;
using testing::reference_excavator;

const HydraulicParameters& hydraulics() { return reference_excavator().hydraulics; }

double grid_point(double lower, double upper, int i, int n) {
  return lower + (upper - lower) * static_cast<double>(i) / static_cast<double>(n);
}

// ---- Force limits ----

// Reference machine: 350 bar; boom 2 × Ø120/Ø85 mm, arm Ø140/Ø100 mm, bucket Ø120/Ø85 mm. By hand:
//   piston Ø120: π/4·0.120² = 0.0113097 m²,  annulus Ø120/Ø85: π/4·(0.120² − 0.085²) = 0.0056352 m²
//   piston Ø140: π/4·0.140² = 0.0153938 m²,  annulus Ø140/Ø100: π/4·(0.140² − 0.100²) = 0.0075398 m²
// times 35·10⁶ Pa (and × 2 for the boom's pair):
constexpr double kBoomPush_N = 791681.35;
constexpr double kBoomPull_N = 394466.23;
constexpr double kArmPush_N = 538783.14;
constexpr double kArmPull_N = 263893.78;
constexpr double kBucketPush_N = 395840.67;
constexpr double kBucketPull_N = 197233.11;

TEST(CylinderForceLimits, ArePressureTimesPistonAreaPushingAndAnnulusAreaPulling) {
  const CylinderForceLimits limits = cylinder_force_limits(hydraulics());
  EXPECT_NEAR(limits.push_N(0), kBoomPush_N, 0.01);
  EXPECT_NEAR(limits.pull_N(0), kBoomPull_N, 0.01);
  EXPECT_NEAR(limits.push_N(1), kArmPush_N, 0.01);
  EXPECT_NEAR(limits.pull_N(1), kArmPull_N, 0.01);
  EXPECT_NEAR(limits.push_N(2), kBucketPush_N, 0.01);
  EXPECT_NEAR(limits.pull_N(2), kBucketPull_N, 0.01);
}

TEST(CylinderForceLimits, ScaleWithPressureAndCylinderCount) {
  HydraulicParameters h = hydraulics();
  h.system_pressure_Pa = 175e5;  // half the pressure: half the force
  h.boom.count = 1;              // one boom cylinder instead of two: half again
  const CylinderForceLimits limits = cylinder_force_limits(h);
  EXPECT_NEAR(limits.push_N(0), kBoomPush_N / 4.0, 0.01);
  EXPECT_NEAR(limits.pull_N(0), kBoomPull_N / 4.0, 0.01);
  EXPECT_NEAR(limits.push_N(1), kArmPush_N / 2.0, 0.01);
  EXPECT_NEAR(limits.pull_N(2), kBucketPull_N / 2.0, 0.01);
}

TEST(CylinderSaturation, ForcesInsideTheLimitsPassUnchanged) {
  const CylinderForceLimits limits = cylinder_force_limits(hydraulics());
  CylinderForces f(7.0e5, -2.0e5, 1.0e5);
  const CylinderForces before = f;
  EXPECT_EQ(saturate_cylinder_forces(limits, f), 0);
  EXPECT_EQ(f, before);
  // Exactly on a limit is inside.
  f = CylinderForces(limits.push_N(0), -limits.pull_N(1), limits.push_N(2));
  EXPECT_EQ(saturate_cylinder_forces(limits, f), 0);
}

TEST(CylinderSaturation, ClampsPushToThePistonLimitAndPullToTheAnnulusLimitAndCountsThem) {
  const CylinderForceLimits limits = cylinder_force_limits(hydraulics());
  CylinderForces f(2.0e6, -1.0e6, 1.0e3);
  EXPECT_EQ(saturate_cylinder_forces(limits, f), 2);
  EXPECT_NEAR(f(0), kBoomPush_N, 0.01);
  EXPECT_NEAR(f(1), -kArmPull_N, 0.01);
  EXPECT_EQ(f(2), 1.0e3);
  f = CylinderForces(-5.0e5, 6.0e5, -3.0e5);  // every one out: boom pull, arm push, bucket pull
  EXPECT_EQ(saturate_cylinder_forces(limits, f), 3);
  EXPECT_NEAR(f(0), -kBoomPull_N, 0.01);
  EXPECT_NEAR(f(1), kArmPush_N, 0.01);
  EXPECT_NEAR(f(2), -kBucketPull_N, 0.01);
}

// ---- Lengths and Γ ----

TEST(CylinderGeometry, LeverCylinderLengthFollowsTheLawOfCosinesOfItsPins) {
  // docs/MODEL.md: L² = ra² + rb² − 2·ra·rb·cos(θ + offset); boom ra = 1.00, rb = 3.00, offset
  // 1.23 rad; arm ra = 2.95, rb = 0.90, offset 0.09 rad. At θ2 = 0.3 and θ3 = −1.5:
  //   boom: √(1 + 9 − 6·cos 1.53)            = 3.1233 m
  //   arm:  √(8.7025 + 0.81 − 5.31·cos(−1.41)) = 2.9432 m
  const CylinderState c = cylinder_state(hydraulics(), JointVector(0.3, -1.5, -1.0));
  ASSERT_TRUE(c.assembled);
  EXPECT_NEAR(c.length_m(0), std::sqrt(10.0 - 6.0 * std::cos(1.53)), 1e-12);
  EXPECT_NEAR(c.length_m(1), std::sqrt(2.95 * 2.95 + 0.81 - 2.0 * 2.95 * 0.90 * std::cos(-1.41)), 1e-12);
  EXPECT_NEAR(c.length_m(0), 3.1233, 1e-4);
  EXPECT_NEAR(c.length_m(1), 2.9432, 1e-4);
}

TEST(CylinderGeometry, MomentArmIsTheDerivativeOfCylinderLengthOverTheJointBox) {
  const JointLimits& lim = reference_excavator().joint_limits;
  constexpr int kSteps = 40;
  constexpr double kStep_rad = 1e-6;
  double worst_m = 0.0;
  for (int joint = 0; joint < kJoints; ++joint) {
    for (int i = 0; i <= kSteps; ++i) {
      JointVector theta(0.1, -1.5, -1.0);
      theta(joint) = grid_point(lim.lower_rad(joint), lim.upper_rad(joint), i, kSteps);
      JointVector step = JointVector::Zero();
      step(joint) = kStep_rad;
      const CylinderState plus = cylinder_state(hydraulics(), theta + step);
      const CylinderState minus = cylinder_state(hydraulics(), theta - step);
      const CylinderState here = cylinder_state(hydraulics(), theta);
      ASSERT_TRUE(plus.assembled && minus.assembled && here.assembled) << "θ = " << theta.transpose();
      const double numeric = (plus.length_m(joint) - minus.length_m(joint)) / (2.0 * kStep_rad);
      const double error = std::abs(here.moment_arm_m(joint) - numeric);
      worst_m = std::max(worst_m, error);
      ASSERT_LT(error, 1e-7) << "cylinder " << joint << " at θ = " << theta.transpose()
                             << ": Γ = " << here.moment_arm_m(joint) << " m, dL/dθ = " << numeric << " m";
    }
  }
  record_measurement("worst_moment_arm_error_m", worst_m);
}

TEST(CylinderGeometry, EachCylinderTurnsOnlyItsOwnJoint) {
  // Γ is diagonal: a cylinder's length depends on its joint alone.
  const JointVector base(0.2, -1.3, -0.8);
  const CylinderState reference = cylinder_state(hydraulics(), base);
  for (int moved = 0; moved < kJoints; ++moved) {
    JointVector theta = base;
    theta(moved) += 0.3;
    const CylinderState c = cylinder_state(hydraulics(), theta);
    for (int other = 0; other < kJoints; ++other) {
      if (other == moved) continue;
      EXPECT_EQ(c.length_m(other), reference.length_m(other)) << "moving joint " << moved;
      EXPECT_EQ(c.moment_arm_m(other), reference.moment_arm_m(other)) << "moving joint " << moved;
    }
  }
  const JointMatrix gamma = moment_arm_matrix_Gamma(hydraulics(), base);
  EXPECT_EQ(JointVector(gamma.diagonal()), reference.moment_arm_m);
  EXPECT_EQ(gamma(0, 1), 0.0);
  EXPECT_EQ(gamma(1, 0), 0.0);
  EXPECT_EQ(gamma(0, 2), 0.0);
  EXPECT_EQ(gamma(2, 1), 0.0);
}

TEST(CylinderGeometry, GammaIsInvertibleWithOneSignOverTheWholeJointBox) {
  // 0.2 m is a fifth of the boom's largest moment arm (1 m): every cylinder keeps real leverage
  // (and the controller's 1 mm singularity guard is never approached). One sign per cylinder
  // means dL/dθ cannot cross zero between the grid points either.
  constexpr double kLeastUsefulMomentArm_m = 0.2;
  const JointLimits& lim = reference_excavator().joint_limits;
  constexpr int kSteps = 2000;
  // Extending the boom cylinders raises θ2; extending the arm or bucket cylinder lowers θ3 or θ4.
  const double expected_sign[kJoints] = {+1.0, -1.0, -1.0};
  for (int joint = 0; joint < kJoints; ++joint) {
    double smallest = 1e300;
    for (int i = 0; i <= kSteps; ++i) {
      JointVector theta(0.0, -1.5, -1.0);
      theta(joint) = grid_point(lim.lower_rad(joint), lim.upper_rad(joint), i, kSteps);
      const CylinderState c = cylinder_state(hydraulics(), theta);
      ASSERT_TRUE(c.assembled) << "the bucket linkage does not close at θ = " << theta.transpose();
      const double arm = c.moment_arm_m(joint);
      ASSERT_GT(arm * expected_sign[joint], kLeastUsefulMomentArm_m)
          << "cylinder " << joint << " has moment arm " << arm << " m at θ = " << theta.transpose();
      smallest = std::min(smallest, std::abs(arm));
    }
    record_measurement("smallest_moment_arm_m_joint" + std::to_string(joint + 2), smallest);
  }
}

TEST(CylinderGeometry, ALinkageThatCannotCloseIsAStatusWithZeroMomentArmNotNaN) {
  // θ4 = 2.5 rad (far above the bucket's 0.5 rad limit) pulls the four-bar apart.
  const CylinderState c = cylinder_state(hydraulics(), JointVector(0.0, -1.5, 2.5));
  EXPECT_FALSE(c.assembled);
  EXPECT_TRUE(c.length_m.allFinite());
  EXPECT_TRUE(c.moment_arm_m.allFinite());
  EXPECT_EQ(c.moment_arm_m(2), 0.0);
  EXPECT_EQ(moment_arm_matrix_Gamma(hydraulics(), JointVector(0.0, -1.5, 2.5))(2, 2), 0.0);
}

}  // namespace
}  // namespace excavator::model
