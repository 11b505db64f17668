// The desired digging stroke (the paper's Figure 4) on the default excavator: the reference end
// points, depth and duration, the bucket cutting along its path, every joint inside its limits,
// and the paper's first-order forward differences for the joint rates.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <memory>
#include <numbers>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/desired_trajectory.hpp"
#include "firmware/model/kinematics.hpp"
#include "tests/model/record_measurement.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::control {
namespace {

using testing::record_measurement;
using testing::reference_configuration;
using testing::reference_excavator;

constexpr double kPeriod_s = 0.01;
constexpr std::size_t kSamples = 200;
constexpr double kAttackOffset_rad = 0.5;  // config/default.toml, model.bucket_attack_offset_rad

double wrapped(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

/// The plan is a ~300 kB table (static storage on the target); the heap is fine in a test.
struct Plan {
  std::unique_ptr<DesiredTrajectory> table = std::make_unique<DesiredTrajectory>();
  TrajectoryBuild build;
};

Plan build(const DiggingPathSpec& spec, config::Scenario scenario = config::Scenario::homogeneous,
           const model::ExcavatorParameters& nominal = reference_excavator(), double period_s = kPeriod_s) {
  Plan plan;
  plan.build = build_desired_trajectory(nominal, spec, config::expected_soil(reference_configuration(), scenario),
                                        period_s, *plan.table);
  return plan;
}

const Plan& default_plan() {
  static const Plan plan = build(reference_configuration().trajectory);
  return plan;
}

const DesiredTrajectory& plan() { return *default_plan().table; }

// The documented path (desired_trajectory.hpp), written out independently:
//   u(t) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/2 s;  x = 6.5 − 2.5·u;  z = −1.5 − 0.3·(1 − (2u − 1)⁴).
double progress(double t_s) {
  const double tau = t_s / 2.0;
  return 10.0 * std::pow(tau, 3) - 15.0 * std::pow(tau, 4) + 6.0 * std::pow(tau, 5);
}
PlaneVector path_m(double u) { return {6.5 - 2.5 * u, -1.5 - 0.3 * (1.0 - std::pow(2.0 * u - 1.0, 4))}; }
double tangent_angle_rad(double u) { return std::atan2(0.3 * 4.0 * std::pow(2.0 * u - 1.0, 3) * 2.0, -2.5); }

TEST(DesiredTrajectory, DefaultStrokeBuildsTwoHundredSamplesOfTenMilliseconds) {
  ASSERT_EQ(default_plan().build.status, TrajectoryStatus::ok) << to_string(default_plan().build.status);
  EXPECT_EQ(plan().samples(), kSamples);
  EXPECT_EQ(plan().sample_period_s(), kPeriod_s);
  for (std::size_t k = 0; k <= kSamples; ++k) EXPECT_NEAR(plan().at(k).time_s, 0.01 * static_cast<double>(k), 1e-12);
  EXPECT_NEAR(plan().at(kSamples).time_s, 2.00, 1e-12);
}

TEST(DesiredTrajectory, StartsAndEndsOnTheSurfaceAtIssueTwosPoints) {
  EXPECT_NEAR(plan().at(0).tip_m.x(), 6.50, 1e-12);
  EXPECT_NEAR(plan().at(0).tip_m.y(), -1.50, 1e-12);
  EXPECT_NEAR(plan().at(kSamples).tip_m.x(), 4.00, 1e-12);
  EXPECT_NEAR(plan().at(kSamples).tip_m.y(), -1.50, 1e-12);
  // Past the end the plan holds its end pose.
  EXPECT_EQ(plan().at(kSamples + 50).tip_m, plan().at(kSamples).tip_m);
  EXPECT_EQ(plan().at(kSamples + 50).theta_rad, plan().at(kSamples).theta_rad);
}

TEST(DesiredTrajectory, ReachesThirtyCentimetresBelowTheSurfaceAtMidStroke) {
  double deepest_z = 0.0;
  std::size_t deepest_k = 0;
  for (std::size_t k = 0; k <= kSamples; ++k) {
    if (plan().at(k).tip_m.y() < deepest_z) {
      deepest_z = plan().at(k).tip_m.y();
      deepest_k = k;
    }
  }
  EXPECT_NEAR(deepest_z, -1.80, 1e-9);
  EXPECT_EQ(deepest_k, 100U);  // minimum jerk is symmetric: u = 1/2 at t = 1 s
  // Never above the surface.
  for (std::size_t k = 0; k <= kSamples; ++k) EXPECT_LE(plan().at(k).tip_m.y(), -1.50 + 1e-12) << "k = " << k;
}

TEST(DesiredTrajectory, TipFollowsTheDocumentedPathAndTheJointsReachIt) {
  const model::ExcavatorParameters& p = reference_excavator();
  for (std::size_t k = 0; k <= kSamples; ++k) {
    const TrajectorySample& s = plan().at(k);
    const PlaneVector expected = path_m(progress(s.time_s));
    ASSERT_LT((s.tip_m - expected).norm(), 1e-12) << "k = " << k;
    // θd comes from inverse kinematics: forward kinematics must land on the tip.
    ASSERT_LT((model::tip_position_m(p, s.theta_rad) - s.tip_m).norm(), 1e-9) << "k = " << k;
  }
}

TEST(DesiredTrajectory, BucketAngleIsThePathTangentPlusTheAttackOffset) {
  ASSERT_EQ(reference_excavator().bucket_attack_offset_rad, kAttackOffset_rad);
  for (std::size_t k = 0; k <= kSamples; ++k) {
    const TrajectorySample& s = plan().at(k);
    const double expected = tangent_angle_rad(progress(s.time_s)) + kAttackOffset_rad;
    ASSERT_NEAR(wrapped(s.bucket_angle_rad - expected), 0.0, 1e-12) << "k = " << k;
    // …and the joint angles realise it: θ2 + θ3 + θ4 = θ234 (mod 2π).
    ASSERT_NEAR(wrapped(model::bucket_angle_rad(s.theta_rad) - expected), 0.0, 1e-9) << "k = " << k;
  }
}

TEST(DesiredTrajectory, BucketCutsAlongTheDirectionTheTipActuallyMoves) {
  // Independent of the path formula: the chord between the neighbouring samples is the tip's
  // direction of motion to O(T²); the cutting direction θ234 − offset must be parallel to it.
  double worst_rad = 0.0;
  for (std::size_t k = 1; k < kSamples; ++k) {
    const PlaneVector chord = plan().at(k + 1).tip_m - plan().at(k - 1).tip_m;
    const double cutting = plan().at(k).bucket_angle_rad - kAttackOffset_rad;
    const double error = std::abs(wrapped(std::atan2(chord.y(), chord.x()) - cutting));
    worst_rad = std::max(worst_rad, error);
    EXPECT_LT(error, 0.01) << "k = " << k;
  }
  record_measurement("worst_cutting_direction_error_rad", worst_rad);
}

TEST(DesiredTrajectory, EveryJointStaysInsideItsLimits) {
  const model::JointLimits& lim = reference_excavator().joint_limits;
  for (std::size_t k = 0; k <= kSamples; ++k) {
    const JointVector& theta = plan().at(k).theta_rad;
    for (int j = 0; j < model::kJoints; ++j) {
      EXPECT_GE(theta(j), lim.lower_rad(j)) << "joint " << j + 2 << " at k = " << k;
      EXPECT_LE(theta(j), lim.upper_rad(j)) << "joint " << j + 2 << " at k = " << k;
    }
  }
}

TEST(DesiredTrajectory, RatesAreFirstOrderForwardDifferencesOfThePositions) {
  // The paper: θ̇d(k) = (θd(k+1) − θd(k))/T and θ̈d(k) = (θ̇d(k+1) − θ̇d(k))/T.
  for (std::size_t k = 0; k < kSamples; ++k) {
    const TrajectorySample& s = plan().at(k);
    const TrajectorySample& next = plan().at(k + 1);
    const JointVector velocity = (next.theta_rad - s.theta_rad) / kPeriod_s;
    ASSERT_LT((s.theta_dot_rad_s - velocity).cwiseAbs().maxCoeff(), 1e-9) << "k = " << k;
    const JointVector acceleration = (next.theta_dot_rad_s - s.theta_dot_rad_s) / kPeriod_s;
    ASSERT_LT((s.theta_ddot_rad_s2 - acceleration).cwiseAbs().maxCoeff(), 1e-7) << "k = " << k;
  }
}

TEST(DesiredTrajectory, StartsAndEndsAtRest) {
  // The end pose holds still; the first sample moves only by minimum jerk's first 10 ms,
  // u(0.01 s) = 10·0.005³ ≈ 1.2e-6, which is micro-radians per second.
  EXPECT_EQ(plan().at(kSamples).theta_dot_rad_s, JointVector::Zero());
  EXPECT_EQ(plan().at(kSamples).theta_ddot_rad_s2, JointVector::Zero());
  EXPECT_LT(plan().at(0).theta_dot_rad_s.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(plan().at(kSamples - 1).theta_dot_rad_s.cwiseAbs().maxCoeff(), 1e-3);
  // While mid-stroke it does move.
  EXPECT_GT(plan().at(100).theta_dot_rad_s.cwiseAbs().maxCoeff(), 0.1);
}

TEST(DesiredTrajectory, ExpectedSoilFillsTheBucketMonotonicallyAndResistsTheMotion) {
  double previous_volume = 0.0;
  for (std::size_t k = 0; k <= kSamples; ++k) {
    const TrajectorySample& s = plan().at(k);
    EXPECT_GE(s.expected_soil_volume_m3, previous_volume) << "k = " << k;
    EXPECT_LE(s.expected_soil_volume_m3, 0.9) << "k = " << k;
    EXPECT_NEAR(s.expected_payload_kg, 1800.0 * s.expected_soil_volume_m3, 1e-9) << "homogeneous silty clay, k = " << k;
    previous_volume = s.expected_soil_volume_m3;
    if (k > 0 && k < kSamples) {
      // The soil's force on the tip opposes the tip's motion.
      const PlaneVector motion = plan().at(k + 1).tip_m - plan().at(k - 1).tip_m;
      EXPECT_LT(s.expected_force_on_tip_N.dot(motion), 0.0) << "k = " << k;
    }
  }
  EXPECT_EQ(plan().at(0).expected_force_on_tip_N, PlaneVector::Zero()) << "the tip starts on the surface";
  EXPECT_GT(plan().at(kSamples).expected_soil_volume_m3, 0.3);
  record_measurement("expected_soil_volume_m3", plan().at(kSamples).expected_soil_volume_m3);
}

TEST(DesiredTrajectory, FreeMotionExpectsNoSoil) {
  const Plan free = build(reference_configuration().trajectory, config::Scenario::free);
  ASSERT_EQ(free.build.status, TrajectoryStatus::ok);
  for (std::size_t k = 0; k <= kSamples; ++k) {
    EXPECT_EQ(free.table->at(k).expected_force_on_tip_N, PlaneVector::Zero());
    EXPECT_EQ(free.table->at(k).expected_payload_kg, 0.0);
    // The motion itself does not depend on the soil.
    EXPECT_EQ(free.table->at(k).theta_rad, plan().at(k).theta_rad);
  }
}

TEST(DesiredTrajectory, MinimumJerkProgressIsHandComputed) {
  EXPECT_EQ(minimum_jerk_progress(0.0, 2.0), 0.0);
  EXPECT_EQ(minimum_jerk_progress(2.0, 2.0), 1.0);
  EXPECT_NEAR(minimum_jerk_progress(1.0, 2.0), 0.5, 1e-15);
  EXPECT_NEAR(minimum_jerk_progress(0.5, 2.0), 10.0 / 64.0 - 15.0 / 256.0 + 6.0 / 1024.0, 1e-15);  // τ = 1/4
  EXPECT_EQ(minimum_jerk_progress(-1.0, 2.0), 0.0);
  EXPECT_EQ(minimum_jerk_progress(3.0, 2.0), 1.0);
}

// ---- Failures are statuses ----

TEST(DesiredTrajectory, InvalidSpecificationsAreRejected) {
  const DiggingPathSpec good = reference_configuration().trajectory;
  DiggingPathSpec spec = good;
  spec.duration_s = 0.0;
  EXPECT_EQ(build(spec).build.status, TrajectoryStatus::invalid_spec);
  spec = good;
  spec.depth_profile_exponent = 3;  // odd: the path would rise above the chord on one side
  EXPECT_EQ(build(spec).build.status, TrajectoryStatus::invalid_spec);
  spec = good;
  spec.depth_profile_exponent = 0;
  EXPECT_EQ(build(spec).build.status, TrajectoryStatus::invalid_spec);
  spec = good;
  spec.start_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(build(spec).build.status, TrajectoryStatus::invalid_spec);
  spec = good;
  spec.end_m = spec.start_m;  // no chord, no direction
  EXPECT_EQ(build(spec).build.status, TrajectoryStatus::invalid_spec);
  spec = good;
  spec.depth_m = -0.1;
  EXPECT_EQ(build(spec).build.status, TrajectoryStatus::invalid_spec);
  EXPECT_EQ(build(good, config::Scenario::homogeneous, reference_excavator(), 0.0).build.status,
            TrajectoryStatus::invalid_spec);
  const Plan rejected = build(spec);
  EXPECT_EQ(rejected.table->samples(), 0U) << "a failed build leaves no plan";
}

TEST(DesiredTrajectory, LongerPlanThanTheTableHoldsIsRejected) {
  DiggingPathSpec spec = reference_configuration().trajectory;
  spec.duration_s = 100.0;  // 10 000 samples > kMaxTrajectorySamples
  EXPECT_EQ(build(spec).build.status, TrajectoryStatus::too_many_samples);
}

TEST(DesiredTrajectory, PathOutOfReachIsUnreachableAtTheFirstSampleBeyondIt) {
  DiggingPathSpec spec = reference_configuration().trajectory;
  spec.start_m = PlaneVector(12.0, -1.5);  // the tip reaches at most a1 + a2 + a3 + a4 = 9.33 m
  const Plan p = build(spec);
  EXPECT_EQ(p.build.status, TrajectoryStatus::unreachable_target);
  EXPECT_EQ(p.build.failed_sample, 0U);
  // Mid-stroke: 8 m deep leaves the reach (z = −9.5 m at mid-stroke) long before the end. The
  // joint limits are lifted so that reach, not a limit, is what fails first.
  model::ExcavatorParameters unlimited = reference_excavator();
  unlimited.joint_limits.lower_rad.setConstant(-10.0);
  unlimited.joint_limits.upper_rad.setConstant(10.0);
  spec = reference_configuration().trajectory;
  spec.depth_m = 8.0;
  const Plan q = build(spec, config::Scenario::homogeneous, unlimited);
  EXPECT_EQ(q.build.status, TrajectoryStatus::unreachable_target) << to_string(q.build.status);
  EXPECT_GT(q.build.failed_sample, 0U);
  EXPECT_LT(q.build.failed_sample, kSamples / 2);
}

TEST(DesiredTrajectory, StrokeEndingTooCloseToTheMachineNeedsTheArmBeyondItsLimit) {
  // Ending 1 m from the swing axis would fold the arm past −2.7 rad late in the stroke.
  DiggingPathSpec spec = reference_configuration().trajectory;
  spec.end_m = PlaneVector(1.0, -1.5);
  const Plan p = build(spec);
  EXPECT_EQ(p.build.status, TrajectoryStatus::joint_limit_violated);
  EXPECT_EQ(p.build.violated_joint, 1);
  EXPECT_GT(p.build.failed_sample, kSamples / 2);
  EXPECT_LE(p.build.failed_sample, kSamples);
}

TEST(DesiredTrajectory, PathNeedingABucketAngleBeyondItsLimitNamesTheJoint) {
  // The default stroke keeps θ4 in about [−1.81, −1.06] rad; an excavator whose bucket may not
  // open beyond −1.5 rad cannot follow it.
  model::ExcavatorParameters narrow = reference_excavator();
  narrow.joint_limits.upper_rad(2) = -1.5;
  const Plan p = build(reference_configuration().trajectory, config::Scenario::homogeneous, narrow);
  EXPECT_EQ(p.build.status, TrajectoryStatus::joint_limit_violated);
  EXPECT_EQ(p.build.violated_joint, 2);
}

}  // namespace
}  // namespace excavator::control
