// The composite controller of Eqs. (7), (10) and (11) on the default excavator and stroke:
// with a perfect model and no error it is the primary computed torque alone; the PD term is
// D(θ)·(−Kp·e − Kv·ė) through Γ(θ)⁻¹; and Kf acts on the joint-space load error with the sign
// documented in digging_controller.hpp (Kf = −I cancels a force error), checked by hand.
#include <Eigen/LU>
#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <numbers>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/digging_controller.hpp"
#include "firmware/model/kinematics.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::control {
namespace {

using model::CoriolisModel;
using testing::reference_configuration;
using testing::reference_excavator;

ControllerSettings default_settings(CoriolisModel coriolis = CoriolisModel::full) {
  ControllerSettings settings;
  EXPECT_TRUE(config::controller_settings(reference_configuration().controller, settings));
  settings.coriolis = coriolis;
  return settings;
}

const DesiredTrajectory& default_plan() {
  static const std::unique_ptr<DesiredTrajectory> plan = [] {
    auto table = std::make_unique<DesiredTrajectory>();
    const config::DigConfiguration& c = reference_configuration();
    const TrajectoryBuild b =
        build_desired_trajectory(c.nominal, c.trajectory, config::expected_soil(c, config::Scenario::homogeneous),
                                 c.timing.sample_period_s, *table);
    EXPECT_EQ(b.status, TrajectoryStatus::ok);
    return table;
  }();
  return *plan;
}

/// What the sensors would report if the machine were exactly on the plan at `desired`.
JointMeasurement on_plan(const TrajectorySample& desired) {
  JointMeasurement m;
  m.theta_rad = desired.theta_rad;
  m.theta_dot_rad_s = desired.theta_dot_rad_s;
  m.bucket_force = model::tip_force_to_sensor(desired.expected_force_on_tip_N, desired.bucket_angle_rad,
                                              reference_excavator().bucket_attack_offset_rad);
  return m;
}

JointVector moment_arms(const JointVector& theta) {
  return model::cylinder_state(reference_excavator().hydraulics, theta).moment_arm_m;
}

double relative_error(const JointVector& got, const JointVector& expected) {
  return (got - expected).cwiseAbs().maxCoeff() / (expected.cwiseAbs().maxCoeff() + 1.0);
}

// ---- Perfect model, zero error: the primary controller alone (Eq. (7)) ----

void expect_primary_only_along_the_plan(CoriolisModel coriolis) {
  const model::ExcavatorParameters& p = reference_excavator();
  const DiggingController controller(p, default_settings(coriolis));
  const DesiredTrajectory& plan = default_plan();
  for (std::size_t k = 0; k < plan.samples(); ++k) {
    const TrajectorySample& d = plan.at(k);
    const ControlOutput out = controller.step(d, on_plan(d));
    ASSERT_EQ(out.status, ControlStatus::ok) << "k = " << k;
    ASSERT_EQ(out.saturated_cylinders, 0) << "the default stroke needs no more than the cylinders give, k = " << k;
    // Eq. (7): τ_ff = D·θ̈d + C·θ̇d + G + β·θ̇d + F_load^d, with F_load^d = −Jᵀ(θd)·f^d.
    const JointVector expected_ff = model::inverse_dynamics_Nm(p, d.theta_rad, d.theta_dot_rad_s, d.theta_ddot_rad_s2,
                                                               d.expected_payload_kg, coriolis) -
                                    model::tip_jacobian(p, d.theta_rad).transpose() * d.expected_force_on_tip_N;
    ASSERT_LT(relative_error(out.feedforward_torque_Nm, expected_ff), 1e-12) << "k = " << k;
    // No secondary term: u = Γ(θd)⁻¹·τ_ff exactly, and Γ·u gives τ_ff back.
    ASSERT_LT(relative_error(out.command_N, expected_ff.cwiseQuotient(moment_arms(d.theta_rad))), 1e-12) << "k = " << k;
    ASSERT_LT(relative_error(out.commanded_torque_Nm, expected_ff), 1e-12) << "k = " << k;
    ASSERT_LT((out.measured_force_on_tip_N - d.expected_force_on_tip_N).norm(),
              1e-9 * (d.expected_force_on_tip_N.norm() + 1.0));
    ASSERT_EQ(out.expected_force_on_tip_N, d.expected_force_on_tip_N);
  }
}

TEST(DiggingController, OnThePlanWithAPerfectModelTheSecondaryTermIsZero) {
  expect_primary_only_along_the_plan(CoriolisModel::full);
}

TEST(DiggingController, ReducedModelOnThePlanIsItsOwnInverseDynamicsWithoutCoriolis) {
  expect_primary_only_along_the_plan(CoriolisModel::neglected);
}

TEST(DiggingController, PrimaryTorqueDrivesAPerfectModelAlongThePlannedAcceleration) {
  // Physics, not bookkeeping: Eq. (2) with the commanded cylinder torque and the expected soil
  // force on the tip (τ = Γ·u + Jᵀ·f) must accelerate the machine exactly as planned.
  const model::ExcavatorParameters& p = reference_excavator();
  const DiggingController controller(p, default_settings());
  const DesiredTrajectory& plan = default_plan();
  for (std::size_t k = 0; k < plan.samples(); k += 7) {
    const TrajectorySample& d = plan.at(k);
    const ControlOutput out = controller.step(d, on_plan(d));
    const JointVector torque =
        out.commanded_torque_Nm + model::tip_jacobian(p, d.theta_rad).transpose() * d.expected_force_on_tip_N;
    const JointVector accel =
        model::forward_dynamics_rad_s2(p, d.theta_rad, d.theta_dot_rad_s, torque, d.expected_payload_kg);
    ASSERT_LT((accel - d.theta_ddot_rad_s2).cwiseAbs().maxCoeff(),
              1e-7 * (d.theta_ddot_rad_s2.cwiseAbs().maxCoeff() + 1.0))
        << "k = " << k << ": " << accel.transpose() << " vs planned " << d.theta_ddot_rad_s2.transpose();
  }
}

// ---- The PD term (Eq. (10)) ----

TEST(DiggingController, PositionAndRateErrorsGiveTheDesignedRestoringAcceleration) {
  // Without soil, the secondary torque Γ(θ)·û must be D(θ)·(−Kp·e − Kv·ė): a perfect model then
  // feels exactly the PD acceleration of Eq. (13).
  const model::ExcavatorParameters& p = reference_excavator();
  const ControllerSettings settings = default_settings();
  const DiggingController controller(p, settings);
  TrajectorySample d = default_plan().at(100);
  d.expected_force_on_tip_N.setZero();
  JointMeasurement m;
  const JointVector e(1e-3, -2e-3, 5e-4);
  const JointVector e_dot(0.01, 0.0, -0.01);
  m.theta_rad = d.theta_rad + e;
  m.theta_dot_rad_s = d.theta_dot_rad_s + e_dot;
  const ControlOutput out = controller.step(d, m);
  ASSERT_EQ(out.status, ControlStatus::ok);
  ASSERT_EQ(out.saturated_cylinders, 0);
  // Γ(θ)·u = Γ(θ)·Γ(θd)⁻¹·τ_ff + Γ(θ)·û.
  const JointVector primary_at_theta =
      moment_arms(m.theta_rad).cwiseProduct(out.feedforward_torque_Nm.cwiseQuotient(moment_arms(d.theta_rad)));
  const JointVector secondary = out.commanded_torque_Nm - primary_at_theta;
  const model::JointMatrix d_theta =
      model::rigid_body_terms(p, m.theta_rad, JointVector::Zero(), d.expected_payload_kg).inertia_D;
  const JointVector pd_accel = -settings.gains.kp_1_s2.cwiseProduct(e) - settings.gains.kv_1_s.cwiseProduct(e_dot);
  EXPECT_LT(relative_error(secondary, d_theta * pd_accel), 1e-9);
  // Per joint, the acceleration opposes the error: Kp = 4578.4 1/s², Kv = 80 1/s, so for
  // joint 2: −4578.44·0.001 − 80·0.01 = −5.378 rad/s².
  const JointVector accel = d_theta.lu().solve(secondary);
  EXPECT_NEAR(accel(0), -4578.4365 * 1e-3 - 80.0 * 0.01, 1e-4);
  EXPECT_NEAR(accel(1), -4578.4365 * -2e-3, 1e-4);
  EXPECT_NEAR(accel(2), -4578.4365 * 5e-4 - 80.0 * -0.01, 1e-4);
}

// ---- The force gain Kf: a hand check of its sign ----

// A static pose with hand-computable Jacobian: θd = (π/6, −π/3, −π/3) (the pose of Eq. (1) in
// tests/model/test_kinematics.cpp). Its Jacobian's x row is (0.045, 2.625, 1.33) m/rad.
TrajectorySample static_hand_pose() {
  TrajectorySample d;
  d.theta_rad = JointVector(std::numbers::pi / 6.0, -std::numbers::pi / 3.0, -std::numbers::pi / 3.0);
  d.bucket_angle_rad = model::bucket_angle_rad(d.theta_rad);
  d.tip_m = model::tip_position_m(reference_excavator(), d.theta_rad);
  return d;  // at rest, no soil expected, empty bucket
}

JointVector secondary_torque_for_an_unexpected_push(const JointVector& kf) {
  ControllerSettings settings = default_settings();
  settings.gains.kf = kf;
  const DiggingController controller(reference_excavator(), settings);
  const TrajectorySample d = static_hand_pose();
  JointMeasurement m;
  m.theta_rad = d.theta_rad;
  // The soil pushes the tip 1000 N away from the machine (+x); none was expected.
  m.bucket_force = model::tip_force_to_sensor(PlaneVector(1000.0, 0.0), d.bucket_angle_rad,
                                              reference_excavator().bucket_attack_offset_rad);
  const ControlOutput out = controller.step(d, m);
  EXPECT_EQ(out.status, ControlStatus::ok);
  EXPECT_LT((out.measured_force_on_tip_N - PlaneVector(1000.0, 0.0)).norm(), 1e-9);
  return out.commanded_torque_Nm - out.feedforward_torque_Nm;
}

TEST(DiggingController, DefaultForceGainIsMinusIdentity) {
  EXPECT_EQ(reference_configuration().controller.force_gain_kf, JointVector(-1.0, -1.0, -1.0));
}

TEST(DiggingController, ForceGainMinusIdentityPullsAgainstAnUnexpectedPushByJTransposeF) {
  // ΔF_load = −Jᵀ·Δf = −1000·(0.045, 2.625, 1.33) = (−45, −2625, −1330) N·m, and the secondary
  // torque is −Kf·ΔF_load = ΔF_load for Kf = −I: every joint turns so as to pull the tip back
  // towards the machine (−x), against the push.
  const JointVector tau = secondary_torque_for_an_unexpected_push(JointVector(-1.0, -1.0, -1.0));
  EXPECT_NEAR(tau(0), -45.0, 1e-6);
  EXPECT_NEAR(tau(1), -2625.0, 1e-6);
  EXPECT_NEAR(tau(2), -1330.0, 1e-6);
}

TEST(DiggingController, ForceGainActsJointByJointWithTheDocumentedSign) {
  // Secondary torque_i = −Kf_i·ΔF_load,i = Kf_i·(Jᵀ·Δf)_i.
  const JointVector tau = secondary_torque_for_an_unexpected_push(JointVector(-0.5, -1.0, -2.0));
  EXPECT_NEAR(tau(0), -0.5 * 45.0, 1e-6);
  EXPECT_NEAR(tau(1), -1.0 * 2625.0, 1e-6);
  EXPECT_NEAR(tau(2), -2.0 * 1330.0, 1e-6);
  // Kf = +I would push along with the disturbance (the opposite sign), Kf = 0 ignore it.
  const JointVector along = secondary_torque_for_an_unexpected_push(JointVector(1.0, 1.0, 1.0));
  EXPECT_NEAR(along(1), 2625.0, 1e-6);
  EXPECT_LT(secondary_torque_for_an_unexpected_push(JointVector::Zero()).norm(), 1e-9);
}

TEST(DiggingController, ForceGainMinusIdentityCancelsTheForceErrorInTheDynamics) {
  // Eq. (2) with the real soil force: D·θ̈ = Γ·u + Jᵀ·f − G. With Kf = −I the extra Jᵀ·Δf is
  // exactly compensated, so the pose at rest stays at rest (θ̈ = θ̈d = 0).
  const model::ExcavatorParameters& p = reference_excavator();
  const TrajectorySample d = static_hand_pose();
  const JointVector secondary = secondary_torque_for_an_unexpected_push(JointVector(-1.0, -1.0, -1.0));
  const JointVector feedforward = model::rigid_body_terms(p, d.theta_rad, JointVector::Zero(), 0.0).gravity_G_Nm;
  const JointVector torque =
      feedforward + secondary + model::tip_jacobian(p, d.theta_rad).transpose() * PlaneVector(1000.0, 0.0);
  EXPECT_LT(model::forward_dynamics_rad_s2(p, d.theta_rad, JointVector::Zero(), torque, 0.0).cwiseAbs().maxCoeff(),
            1e-9);
}

// ---- Limits and failures ----

TEST(DiggingController, CommandsBeyondTheCylindersAreSaturatedAndCounted) {
  const DiggingController controller(reference_excavator(), default_settings());
  const TrajectorySample d = default_plan().at(100);
  JointMeasurement m = on_plan(d);
  m.theta_rad += JointVector(-0.5, 0.5, -0.5);  // half a radian off on every joint
  const ControlOutput out = controller.step(d, m);
  ASSERT_EQ(out.status, ControlStatus::ok);
  EXPECT_GT(out.saturated_cylinders, 0);
  const model::CylinderForceLimits& lim = controller.force_limits();
  for (int i = 0; i < model::kJoints; ++i) {
    EXPECT_LE(out.command_N(i), lim.push_N(i));
    EXPECT_GE(out.command_N(i), -lim.pull_N(i));
  }
  EXPECT_EQ(lim.push_N, model::cylinder_force_limits(reference_excavator().hydraulics).push_N);
}

TEST(DiggingController, AMeasuredPoseWhereTheLinkageCannotCloseIsActuatorSingular) {
  const DiggingController controller(reference_excavator(), default_settings());
  const TrajectorySample d = default_plan().at(50);
  JointMeasurement m = on_plan(d);
  m.theta_rad(2) = 2.5;  // the bucket four-bar does not assemble there
  const ControlOutput out = controller.step(d, m);
  EXPECT_EQ(out.status, ControlStatus::actuator_singular);
  EXPECT_EQ(out.command_N, model::CylinderForces::Zero());
  EXPECT_TRUE(out.commanded_torque_Nm.allFinite());
}

}  // namespace
}  // namespace excavator::control
