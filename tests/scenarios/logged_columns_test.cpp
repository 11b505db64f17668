// The logged rows (the columns of trajectory.csv) agree with each other and with the model:
// tip positions are Eq. (1) of the logged angles, tau_ff is the bracket of Eq. (7) on the plan,
// tau is Γ(θ)·f of the logged cylinder forces, and the summary's ‖e_i‖₂/N is what the rows give.
// Every stroke of the default configuration is checked: three soils, full and reduced model.
#include <algorithm>
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <memory>

#include "firmware/control/desired_trajectory.hpp"
#include "firmware/model/dynamics.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"
#include "firmware/model/kinematics.hpp"
#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {
namespace {

using model::JointVector;
using model::PlaneVector;

constexpr double kSamplePeriod_s = 0.01;
constexpr std::size_t kSamples = 200;

// Eq. (1) of the paper with the reference machine's link lengths typed in (a1, a2, a3, a4), so the check does
// not reuse the kinematics code under test.
PlaneVector tip_by_equation_1_m(const JointVector& theta_rad) {
  constexpr double a1 = 0.25, a2 = 5.16, a3 = 2.59, a4 = 1.33;
  const double t2 = theta_rad(0), t23 = t2 + theta_rad(1), t234 = t23 + theta_rad(2);
  return {a1 + a2 * std::cos(t2) + a3 * std::cos(t23) + a4 * std::cos(t234),
          a2 * std::sin(t2) + a3 * std::sin(t23) + a4 * std::sin(t234)};
}

// Torques of ~1e5 N·m computed along different but equivalent operation orders agree to a few
// ulps of their magnitude (measured: 6e-11 N·m); 1e-12 relative leaves room for that and nothing
// else. A wrong term (a missing C·θ̇d, the payload, the load) is many N·m.
double torque_tolerance_Nm(const JointVector& reference) { return 1e-12 * (1.0 + reference.cwiseAbs().maxCoeff()); }

class LoggedColumns : public ::testing::TestWithParam<DigCase> {
 protected:
  void SetUp() override {
    config_ = configuration_for(GetParam().controller_model);
    run_ = run_default_dig(GetParam());
    plan_ = std::make_unique<control::DesiredTrajectory>();
    const control::TrajectoryBuild build = control::build_desired_trajectory(
        config_.nominal, config_.trajectory, config::expected_soil(config_, GetParam().scenario),
        config_.timing.sample_period_s, *plan_);
    ASSERT_EQ(build.status, control::TrajectoryStatus::ok);
    ASSERT_EQ(run_.rows.size(), kSamples) << "one row per control sample of the 2.00 s stroke";
  }

  config::DigConfiguration config_;
  tools::SimulationRun run_;
  std::unique_ptr<control::DesiredTrajectory> plan_;
};

TEST_P(LoggedColumns, TimeColumnHasOneRowPerTenMillisecondSample) {
  for (std::size_t k = 0; k < run_.rows.size(); ++k) {
    EXPECT_NEAR(run_.rows[k].t_s, static_cast<double>(k) * kSamplePeriod_s, 1e-12) << "row " << k;
  }
}

TEST_P(LoggedColumns, DesiredColumnsAreThePlanAndItsForwardDifferences) {
  for (std::size_t k = 0; k < kSamples; ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    const control::TrajectorySample& d = plan_->at(k);
    EXPECT_EQ(r.theta_d_rad, d.theta_rad) << "row " << k;
    EXPECT_EQ(r.dtheta_d_rad_s, d.theta_dot_rad_s) << "row " << k;
    EXPECT_EQ(r.ddtheta_d_rad_s2, d.theta_ddot_rad_s2) << "row " << k;
    EXPECT_EQ(r.tip_d_m, d.tip_m) << "row " << k;
    EXPECT_EQ(r.force_d_N, d.expected_force_on_tip_N) << "row " << k;
    // The paper's first-order forward differences, recomputed from the logged columns.
    const JointVector next_theta = plan_->at(k + 1).theta_rad;
    const JointVector next_rate = plan_->at(k + 1).theta_dot_rad_s;
    const JointVector rate = (next_theta - r.theta_d_rad) / kSamplePeriod_s;
    const JointVector accel = (next_rate - r.dtheta_d_rad_s) / kSamplePeriod_s;
    EXPECT_LE((r.dtheta_d_rad_s - rate).cwiseAbs().maxCoeff(), 1e-9) << "row " << k;
    EXPECT_LE((r.ddtheta_d_rad_s2 - accel).cwiseAbs().maxCoeff(), 1e-9) << "row " << k;
  }
}

TEST_P(LoggedColumns, TipColumnsAreForwardKinematicsOfTheLoggedAngles) {
  for (std::size_t k = 0; k < kSamples; ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    EXPECT_LE((r.tip_m - tip_by_equation_1_m(r.theta_rad)).norm(), 1e-12)
        << "row " << k << ": x_tip, z_tip = " << r.tip_m.transpose() << ", Eq. (1) of theta2..4 gives "
        << tip_by_equation_1_m(r.theta_rad).transpose();
    EXPECT_LE((r.tip_d_m - tip_by_equation_1_m(r.theta_d_rad)).norm(), 1e-12)
        << "row " << k << ": x_tip_d, z_tip_d = " << r.tip_d_m.transpose() << ", Eq. (1) of theta_d gives "
        << tip_by_equation_1_m(r.theta_d_rad).transpose();
  }
}

TEST_P(LoggedColumns, FeedforwardTorqueIsInverseDynamicsOfThePlanPlusTheExpectedLoad) {
  const model::CoriolisModel controller_model = GetParam().controller_model;
  for (std::size_t k = 0; k < kSamples; ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    const double payload_kg = plan_->at(k).expected_payload_kg;
    EXPECT_EQ(r.bucket_mass_d_kg, config_.nominal.bucket.mass_kg + payload_kg) << "row " << k;
    // Eq. (7)'s bracket: D·θ̈d + C·θ̇d + G + β·θ̇d on the plan, plus F_load^d = −Jᵀ(θd)·f^d.
    const JointVector expected_load_Nm =
        -(model::tip_jacobian(config_.nominal, r.theta_d_rad).transpose() * r.force_d_N);
    const JointVector expected = model::inverse_dynamics_Nm(config_.nominal, r.theta_d_rad, r.dtheta_d_rad_s,
                                                            r.ddtheta_d_rad_s2, payload_kg, controller_model) +
                                 expected_load_Nm;
    EXPECT_LE((r.tau_ff_Nm - expected).cwiseAbs().maxCoeff(), torque_tolerance_Nm(expected))
        << "row " << k << ": tau_ff = " << r.tau_ff_Nm.transpose() << ", inverse dynamics of the plan gives "
        << expected.transpose();
  }
}

TEST_P(LoggedColumns, FeedforwardUsesTheSelectedModelNotTheOther) {
  // Proves the model switch reaches the controller: the other model's inverse dynamics must
  // differ from tau_ff by far more than rounding somewhere along the stroke.
  const model::CoriolisModel other = GetParam().controller_model == model::CoriolisModel::full
                                         ? model::CoriolisModel::neglected
                                         : model::CoriolisModel::full;
  double largest_difference_Nm = 0.0;
  for (std::size_t k = 0; k < kSamples; ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    const JointVector other_tau =
        model::inverse_dynamics_Nm(config_.nominal, r.theta_d_rad, r.dtheta_d_rad_s, r.ddtheta_d_rad_s2,
                                   plan_->at(k).expected_payload_kg, other) -
        model::tip_jacobian(config_.nominal, r.theta_d_rad).transpose() * r.force_d_N;
    largest_difference_Nm = std::max(largest_difference_Nm, (r.tau_ff_Nm - other_tau).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest_difference_Nm, 10.0) << "Coriolis/centripetal torques along the stroke";
}

TEST_P(LoggedColumns, AppliedTorqueIsGammaTimesTheCylinderForces) {
  for (std::size_t k = 0; k < kSamples; ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    const JointVector expected =
        model::moment_arm_matrix_Gamma(config_.plant.model.hydraulics, r.theta_rad) * r.cylinder_force_N;
    EXPECT_LE((r.tau_Nm - expected).cwiseAbs().maxCoeff(), torque_tolerance_Nm(expected))
        << "row " << k << ": tau = " << r.tau_Nm.transpose() << ", Gamma(theta)*f = " << expected.transpose();
  }
}

TEST_P(LoggedColumns, SoilForceColumnsAreOneForceAtPointOneRadian) {
  // Eq. (3): F_t = F·cos 0.1, F_n = −F·sin 0.1, and (fx, fz) is the same force in the base frame.
  for (std::size_t k = 0; k < kSamples; ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    EXPECT_NEAR(r.force_N.norm(), std::hypot(r.ft_N, r.fn_N), 1e-9 * (1.0 + r.force_N.norm())) << "row " << k;
    EXPECT_NEAR(r.fn_N, -std::tan(0.1) * r.ft_N, 1e-9 * (1.0 + std::abs(r.ft_N))) << "row " << k;
    EXPECT_GE(r.ft_N, 0.0) << "row " << k << ": the soil resists, it never pulls the bucket along";
  }
}

TEST_P(LoggedColumns, SummaryIsWhatTheRowsGive) {
  std::array<double, 3> sum_sq{}, max_abs{}, max_force{};
  double max_tip = 0.0;
  for (const tools::SampleRecord& r : run_.rows) {
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double e = r.theta_rad(i) - r.theta_d_rad(i);
      sum_sq[u] += e * e;
      max_abs[u] = std::max(max_abs[u], std::abs(e));
      max_force[u] = std::max(max_force[u], std::abs(r.cylinder_force_N(i)));
    }
    max_tip = std::max(max_tip, (r.tip_m - r.tip_d_m).norm());
  }
  const tools::DigSummary& s = run_.summary;
  EXPECT_EQ(s.samples, kSamples);
  EXPECT_EQ(s.sample_period_s, 0.01);
  EXPECT_EQ(s.subinterval_s, 0.001);
  for (std::size_t i = 0; i < 3; ++i) {
    const double norm_over_n = std::sqrt(sum_sq[i]) / static_cast<double>(kSamples);
    EXPECT_DOUBLE_EQ(s.error_norm_over_n_rad[i], norm_over_n) << "joint " << i;
    EXPECT_DOUBLE_EQ(s.max_abs_error_rad[i], max_abs[i]) << "joint " << i;
    EXPECT_DOUBLE_EQ(s.max_abs_cylinder_force_N[i], max_force[i]) << "joint " << i;
  }
  EXPECT_DOUBLE_EQ(s.max_tip_error_m, max_tip);
  // The summary's volume is the plant's after the last subinterval, the last row's is at t = 1.99 s.
  EXPECT_GE(s.soil_volume_m3, run_.rows.back().soil_volume_m3);
}

INSTANTIATE_TEST_SUITE_P(DefaultExcavator, LoggedColumns, ::testing::ValuesIn(every_case()), DigCaseName());

}  // namespace
}  // namespace excavator::scenario_tests
