// Forward kinematics (Eq. (1) of the paper), the tip Jacobian and the closed-form inverse
// kinematics of the default excavator, against hand-computed poses, finite differences and
// the FK/IK round trip over the joint box.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>
#include <utility>

#include "firmware/model/inverse_kinematics.hpp"
#include "firmware/model/kinematics.hpp"
#include "tests/model/record_measurement.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::record_measurement;
using testing::reference_excavator;

constexpr double kPi = std::numbers::pi;

// The reference machine's link lengths, written out so a wrong default file cannot hide behind itself.
constexpr double kA1_m = 0.25;
constexpr double kA2_m = 5.16;
constexpr double kA3_m = 2.59;
constexpr double kA4_m = 1.33;

bool all_finite(const JointVector& v) { return v.allFinite(); }

// Points 0..n of [lower, upper], both ends included.
double grid_point(double lower, double upper, int i, int n) {
  return lower + (upper - lower) * static_cast<double>(i) / static_cast<double>(n);
}

TEST(ForwardKinematics, StretchedOutChainReachesTheSumOfTheLinkLengthsAlongX) {
  const PlaneVector tip = tip_position_m(reference_excavator(), JointVector::Zero());
  EXPECT_NEAR(tip.x(), kA1_m + kA2_m + kA3_m + kA4_m, 1e-12);  // 9.33 m
  EXPECT_NEAR(tip.y(), 0.0, 1e-12);
}

TEST(ForwardKinematics, HandComputedPoseMatchesEquationOne) {
  // θ = (π/6, −π/3, −π/3): absolute angles θ2 = 30°, θ23 = −30°, θ234 = −90°, so by Eq. (1)
  //   x = a1 + a2·cos30° + a3·cos(−30°) + a4·cos(−90°) = 0.25 + 7.75·(√3/2) = 6.961696...
  //   z = a2·sin30° + a3·sin(−30°) + a4·sin(−90°) = 2.58 − 1.295 − 1.33 = −0.045
  const JointVector theta(kPi / 6.0, -kPi / 3.0, -kPi / 3.0);
  const PlaneVector tip = tip_position_m(reference_excavator(), theta);
  EXPECT_NEAR(tip.x(), 0.25 + 7.75 * std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR(tip.x(), 6.9616969, 1e-6);
  EXPECT_NEAR(tip.y(), -0.045, 1e-12);
  // The wrist (joint 4) is the tip without the bucket: one a4 above it.
  const PlaneVector wrist = wrist_position_m(reference_excavator(), theta);
  EXPECT_NEAR(wrist.x(), tip.x(), 1e-12);
  EXPECT_NEAR(wrist.y(), tip.y() + kA4_m, 1e-12);
  EXPECT_NEAR(bucket_angle_rad(theta), -kPi / 2.0, 1e-15);
}

TEST(ForwardKinematics, BoomStraightUpArmLevelBucketDownIsHandComputed) {
  // θ = (π/2, −π/2, −π/2): boom vertical, arm horizontal forward, bucket hanging.
  //   x = a1 + a3 = 2.84 m, z = a2 − a4 = 3.83 m.
  const PlaneVector tip = tip_position_m(reference_excavator(), JointVector(kPi / 2.0, -kPi / 2.0, -kPi / 2.0));
  EXPECT_NEAR(tip.x(), kA1_m + kA3_m, 1e-12);
  EXPECT_NEAR(tip.y(), kA2_m - kA4_m, 1e-12);
}

TEST(TipJacobian, MatchesCentralFiniteDifferencesOfForwardKinematicsOverTheJointBox) {
  const ExcavatorParameters& p = reference_excavator();
  const JointLimits& lim = p.joint_limits;
  constexpr int kSteps = 6;
  constexpr double kStep_rad = 1e-6;
  double worst = 0.0;
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      for (int k = 0; k <= kSteps; ++k) {
        const JointVector theta(grid_point(lim.lower_rad(0), lim.upper_rad(0), i, kSteps),
                                grid_point(lim.lower_rad(1), lim.upper_rad(1), j, kSteps),
                                grid_point(lim.lower_rad(2), lim.upper_rad(2), k, kSteps));
        const TipJacobian analytic = tip_jacobian(p, theta);
        for (int c = 0; c < kJoints; ++c) {
          JointVector step = JointVector::Zero();
          step(c) = kStep_rad;
          const PlaneVector numeric =
              (tip_position_m(p, theta + step) - tip_position_m(p, theta - step)) / (2.0 * kStep_rad);
          const double error = (analytic.col(c) - numeric).norm();
          worst = std::max(worst, error);
          ASSERT_LT(error, 1e-7) << "column " << c << " at θ = " << theta.transpose() << ": analytic "
                                 << analytic.col(c).transpose() << ", finite difference " << numeric.transpose();
        }
      }
    }
  }
  record_measurement("worst_jacobian_error_m_per_rad", worst);
}

TEST(TipJacobian, HandComputedAtThePoseOfEquationOne) {
  // At θ = (π/6, −π/3, −π/3) the columns are Σ over the links beyond each joint of the link
  // vector turned +90°: ∂x/∂θ2 = −(a2·sin30° + a3·sin(−30°) + a4·sin(−90°)) = 0.045, etc.
  const TipJacobian j = tip_jacobian(reference_excavator(), JointVector(kPi / 6.0, -kPi / 3.0, -kPi / 3.0));
  const double c30 = std::sqrt(3.0) / 2.0;
  EXPECT_NEAR(j(0, 0), 0.045, 1e-12);
  EXPECT_NEAR(j(0, 1), 1.295 + 1.33, 1e-12);
  EXPECT_NEAR(j(0, 2), 1.33, 1e-12);
  EXPECT_NEAR(j(1, 0), (kA2_m + kA3_m) * c30, 1e-12);
  EXPECT_NEAR(j(1, 1), kA3_m * c30, 1e-12);
  EXPECT_NEAR(j(1, 2), 0.0, 1e-12);
}

TEST(InverseKinematics, RoundTripRecoversEveryPoseOfAGridInsideTheJointLimits) {
  // θ3 is negative over its whole range [−2.7, −0.4], so every pose of the box is on the
  // arm-down branch that the inverse kinematics returns.
  const ExcavatorParameters& p = reference_excavator();
  const JointLimits& lim = p.joint_limits;
  ASSERT_LT(lim.upper_rad(1), 0.0) << "the arm range must lie on the arm-down branch";
  constexpr int kSteps = 12;
  int poses = 0;
  double worst_rad = 0.0;
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      for (int k = 0; k <= kSteps; ++k) {
        const JointVector theta(grid_point(lim.lower_rad(0), lim.upper_rad(0), i, kSteps),
                                grid_point(lim.lower_rad(1), lim.upper_rad(1), j, kSteps),
                                grid_point(lim.lower_rad(2), lim.upper_rad(2), k, kSteps));
        const PlaneVector tip = tip_position_m(p, theta);
        const IkResult ik = inverse_kinematics(p, tip, bucket_angle_rad(theta));
        // Poses on the box's faces may round just outside it; only the interior must be ok.
        const bool on_face = i == 0 || i == kSteps || j == 0 || j == kSteps || k == 0 || k == kSteps;
        if (on_face && ik.status == IkStatus::joint_limit_violated) continue;
        ASSERT_EQ(ik.status, IkStatus::ok) << "θ = " << theta.transpose() << " → " << to_string(ik.status);
        const double error = (ik.theta_rad - theta).cwiseAbs().maxCoeff();
        worst_rad = std::max(worst_rad, error);
        ASSERT_LT(error, 1e-9) << "θ = " << theta.transpose() << " came back as " << ik.theta_rad.transpose();
        ASSERT_LT((tip_position_m(p, ik.theta_rad) - tip).norm(), 1e-9);
        ++poses;
      }
    }
  }
  // The interior alone is 11³ poses; most face poses must round trip as well.
  EXPECT_GT(poses, 11 * 11 * 11);
  RecordProperty("round_trip_poses", poses);
  record_measurement("worst_round_trip_error_rad", worst_rad);
}

TEST(InverseKinematics, AcceptsABucketAngleGivenOneTurnAway) {
  // θ234 from an unwrapped tangent may differ by 2π from the sum of the joint angles.
  const ExcavatorParameters& p = reference_excavator();
  const JointVector theta(0.3, -1.6, -1.2);
  const IkResult ik = inverse_kinematics(p, tip_position_m(p, theta), bucket_angle_rad(theta) - 2.0 * kPi);
  ASSERT_EQ(ik.status, IkStatus::ok);
  EXPECT_LT((ik.theta_rad - theta).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(InverseKinematics, TargetBeyondTheReachIsUnreachableAndNotNaN) {
  const IkResult ik = inverse_kinematics(reference_excavator(), PlaneVector(30.0, 0.0), 0.0);
  EXPECT_EQ(ik.status, IkStatus::unreachable);
  EXPECT_TRUE(all_finite(ik.theta_rad)) << ik.theta_rad.transpose();
}

TEST(InverseKinematics, WristOnTheBoomFootIsInsideTheDeadZoneAndUnreachable) {
  // With the wrist at joint 2, |r| = 0 < a2 − a3 = 2.57 m: no boom/arm pose reaches it.
  const double bucket_angle = -0.7;
  const PlaneVector tip(kA1_m + kA4_m * std::cos(bucket_angle), kA4_m * std::sin(bucket_angle));
  const IkResult ik = inverse_kinematics(reference_excavator(), tip, bucket_angle);
  EXPECT_EQ(ik.status, IkStatus::unreachable);
  EXPECT_TRUE(all_finite(ik.theta_rad));
}

TEST(InverseKinematics, NonFiniteTargetIsUnreachableAndNotNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [tip, angle] : {std::pair{PlaneVector(nan, -1.5), 0.0}, std::pair{PlaneVector(5.0, inf), 0.0},
                                   std::pair{PlaneVector(5.0, -1.5), nan}}) {
    const IkResult ik = inverse_kinematics(reference_excavator(), tip, angle);
    EXPECT_EQ(ik.status, IkStatus::unreachable);
    EXPECT_TRUE(all_finite(ik.theta_rad)) << ik.theta_rad.transpose();
  }
}

TEST(InverseKinematics, PoseOutsideEachJointLimitIsReportedWithTheJointAndNoNaN) {
  // Each pose is reachable (arm down) but leaves one joint's range by 0.2–0.5 rad.
  const ExcavatorParameters& p = reference_excavator();
  struct Case {
    JointVector theta_rad;
    int joint;
  };
  const Case cases[] = {
      {JointVector(1.3, -1.5, -1.0), 0},   // boom above +1.0
      {JointVector(-1.2, -1.5, -1.0), 0},  // boom below −1.0
      {JointVector(0.2, -0.2, -1.0), 1},   // arm above −0.4 (but still arm-down)
      {JointVector(0.2, -2.9, -1.0), 1},   // arm below −2.7
      {JointVector(0.2, -1.5, 0.9), 2},    // bucket above +0.5
      {JointVector(0.2, -1.5, -3.0), 2},   // bucket below −2.8
  };
  for (const Case& c : cases) {
    const IkResult ik = inverse_kinematics(p, tip_position_m(p, c.theta_rad), bucket_angle_rad(c.theta_rad));
    EXPECT_EQ(ik.status, IkStatus::joint_limit_violated) << "θ = " << c.theta_rad.transpose();
    EXPECT_EQ(ik.violated_joint, c.joint) << "θ = " << c.theta_rad.transpose();
    EXPECT_TRUE(all_finite(ik.theta_rad));
    // The out-of-limit solution itself is returned, so the caller can say by how much.
    EXPECT_LT((ik.theta_rad - c.theta_rad).cwiseAbs().maxCoeff(), 1e-9) << ik.theta_rad.transpose();
  }
}

TEST(JointLimits, InclusiveBoundsAndTheFirstViolatedJoint) {
  const JointLimits& lim = reference_excavator().joint_limits;
  // The reference machine's ranges.
  EXPECT_EQ(lim.lower_rad, JointVector(-1.0, -2.7, -2.8));
  EXPECT_EQ(lim.upper_rad, JointVector(1.0, -0.4, 0.5));
  int violated = -1;
  EXPECT_TRUE(within_joint_limits(lim, lim.lower_rad, &violated));
  EXPECT_TRUE(within_joint_limits(lim, lim.upper_rad, &violated));
  EXPECT_EQ(violated, -1);
  EXPECT_FALSE(within_joint_limits(lim, JointVector(0.0, -1.0, 0.6), &violated));
  EXPECT_EQ(violated, 2);
  EXPECT_FALSE(within_joint_limits(lim, JointVector(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0), &violated));
  EXPECT_EQ(violated, 1);
}

}  // namespace
}  // namespace excavator::model
