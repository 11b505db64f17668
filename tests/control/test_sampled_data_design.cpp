// The lag's integrals over a held sample and the robust law's sampled-data gains
// (firmware/control/first_order_lag.hpp, sampled_data_design.hpp), checked against hand
// values and against a fine numerical integration of the loop that shares no code with them.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <gtest/gtest.h>

#include "firmware/control/first_order_lag.hpp"
#include "firmware/control/sampled_data_design.hpp"

namespace excavator::control {
namespace {

constexpr double kSample_s = 0.01;
const TransientSpec kPaperSpec{0.10, 0.1};

// The spectral radius of the closed sampled loop for `gains` (the linear analysis of
// docs/ROBUSTNESS.md), with the design's lag inverse and the plant's own lag.
double sampled_loop_pole_radius(const SampledGains& gains, const HeldLag& design_lag, const HeldLag& plant_lag) {
  // The command inverts the design's lag; the plant lags with its own. State
  // [e, ė, F_k (in acceleration units), a_{k−1}]: u_k = (a_k − β_d·F̂_k)/(1 − β_d) with the
  // controller's own model F̂_{k+1} = β_d·F̂_k + (1 − β_d)·u_k = a_k, so F̂_k = a_{k−1}.
  const double h = plant_lag.sample_period_s;
  const double beta_d = lag_decay_per_sample(design_lag);
  const double beta_p = lag_decay_per_sample(plant_lag);
  const double t = plant_lag.time_constant_s;
  const bool lags = beta_p > 0.0;
  // Over one sample, with F(t) = u + (F_k − u)·e^(−t/T): the velocity and displacement added by
  // F_k and by u.
  const double v_f = lags ? t * (1.0 - beta_p) : 0.0;
  const double v_u = h - v_f;
  const double x_f = lags ? t * h - t * t * (1.0 - beta_p) : 0.0;
  const double x_u = 0.5 * h * h - x_f;
  // u_k = c_a·a_k + c_p·a_{k−1}, a_k = −ke·e − kv·ė − ka·a_{k−1}.
  const double c_a = 1.0 / (1.0 - beta_d);
  const double c_p = -beta_d / (1.0 - beta_d);
  Eigen::Matrix4d closed = Eigen::Matrix4d::Zero();
  const Eigen::RowVector4d a_row(-gains.ke_1_s2, -gains.kv_1_s, 0.0, -gains.ka);
  Eigen::RowVector4d u_row = c_a * a_row;
  u_row(3) += c_p;
  Eigen::RowVector4d e_row(1.0, h, x_f, 0.0);
  e_row += x_u * u_row;
  Eigen::RowVector4d v_row(0.0, 1.0, v_f, 0.0);
  v_row += v_u * u_row;
  Eigen::RowVector4d f_row(0.0, 0.0, beta_p, 0.0);
  f_row += (1.0 - beta_p) * u_row;
  closed.row(0) = e_row;
  closed.row(1) = v_row;
  closed.row(2) = f_row;
  closed.row(3) = a_row;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(closed, false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(FirstOrderLag, TenMillisecondsOverATenMillisecondSampleGivesTheHandValues) {
  const HeldLag lag{kSample_s, 0.010};
  // β = e^-1; S1 = h·e^-1/(1 − e^-1); S2 = (h²/2 − h² + h²(1 − e^-1))/(1 − e^-1).
  const double beta = std::exp(-1.0);
  EXPECT_NEAR(lag_decay_per_sample(lag), 0.36787944117, 1e-11);
  EXPECT_NEAR(ramp_first_integral_s(lag), 0.01 * beta / (1.0 - beta), 1e-15);
  EXPECT_NEAR(ramp_first_integral_s(lag), 5.8197670686e-3, 1e-12);
  EXPECT_NEAR(ramp_second_integral_s2(lag), 1e-4 * (0.5 - beta) / (1.0 - beta), 1e-17);
  EXPECT_NEAR(ramp_fraction(lag, 0.0, kSample_s), 0.58197670686, 1e-10);
}

TEST(FirstOrderLag, IntegralsEqualAFineQuadratureOfTheRamp) {
  for (const double t : {0.002, 0.010, 0.030, 0.100}) {
    const HeldLag lag{kSample_s, t};
    const double beta = std::exp(-kSample_s / t);
    const int steps = 200000;
    const double dt = kSample_s / steps;
    double s1 = 0.0;
    double s2 = 0.0;
    double first_ms = 0.0;
    for (int i = 0; i < steps; ++i) {
      const double tm = (i + 0.5) * dt;  // midpoint rule
      const double s = (1.0 - std::exp(-tm / t)) / (1.0 - beta);
      s1 += s * dt;
      s2 += (kSample_s - tm) * s * dt;
      if (tm < 0.001) first_ms += s * dt;
    }
    EXPECT_NEAR(ramp_first_integral_s(lag), s1, 1e-9 * kSample_s) << "T = " << t;
    EXPECT_NEAR(ramp_second_integral_s2(lag), s2, 1e-9 * kSample_s * kSample_s) << "T = " << t;
    EXPECT_NEAR(ramp_fraction(lag, 0.0, 0.001), first_ms / 0.001, 1e-6) << "T = " << t;
  }
}

TEST(FirstOrderLag, NoLagIsThePlainZeroOrderHold) {
  const HeldLag none{kSample_s, 0.0};
  EXPECT_EQ(lag_decay_per_sample(none), 0.0);
  EXPECT_EQ(ramp_first_integral_s(none), kSample_s);
  EXPECT_EQ(ramp_second_integral_s2(none), 0.5 * kSample_s * kSample_s);
  EXPECT_EQ(ramp_fraction(none, 0.003, 0.004), 1.0);
}

// The per-joint loop of the robust law integrated finely (10 µs Euler steps): the error's
// double integrator driven by the cylinders' lagged force, the command held per sample and
// chosen by the lag inverse from the controller's own force model. Returns e after each sample
// from e(0) = 1 at rest; `plant_lag_s` may differ from the design's.
std::array<double, 40> loop_response(const SampledGains& k, double design_lag_s, double plant_lag_s) {
  const double beta = design_lag_s > 0.0 ? std::exp(-kSample_s / design_lag_s) : 0.0;
  double e = 1.0;
  double e_dot = 0.0;
  double force = 0.0;  // the plant's, in acceleration units
  double modelled = 0.0;
  double previous_correction = 0.0;
  std::array<double, 40> out{};
  const int fine = 1000;
  const double dt = kSample_s / fine;
  for (double& sample : out) {
    const double a = -k.ke_1_s2 * e - k.kv_1_s * e_dot - k.ka * previous_correction;
    const double u = (a - beta * modelled) / (1.0 - beta);
    modelled = beta * modelled + (1.0 - beta) * u;
    previous_correction = a;
    for (int i = 0; i < fine; ++i) {
      force = plant_lag_s > 0.0 ? force + dt * (u - force) / plant_lag_s : u;
      e += dt * e_dot + 0.5 * dt * dt * force;
      e_dot += dt * force;
    }
    sample = e;
  }
  return out;
}

double overshoot(const std::array<double, 40>& response) {
  double lowest = 0.0;
  for (const double e : response) lowest = std::min(lowest, e);
  return -lowest;  // from e(0) = 1 towards 0: the undershoot below 0
}

TEST(SampledDataDesign, WithTheActuatorInTheLoopTheResponseKeepsTheSpecifiedShapeAtTenAndThirtyMilliseconds) {
  for (const double lag_s : {0.0, 0.010, 0.030}) {
    const SampledDesign design = design_sampled_gains(kPaperSpec, HeldLag{kSample_s, lag_s}, 0.0);
    ASSERT_EQ(design.status, SampledDesignStatus::ok);
    EXPECT_NEAR(design.pole_radius, std::exp(-0.4), 1e-3) << "exp(-ζ·ωn·h), ζ·ωn = 4 / 0.1 s";
    const auto response = loop_response(design.gains, lag_s, lag_s);
    // The continuous specification: 10 % overshoot, 2 % band by 0.1 s (10 samples).
    EXPECT_NEAR(overshoot(response), 0.10, 0.03) << "lag " << lag_s;
    for (std::size_t k = 12; k < response.size(); ++k) EXPECT_LT(std::abs(response[k]), 0.02) << "sample " << k;
  }
}

TEST(SampledDataDesign, ThePapersContinuousGainsUncompensatedDoNotSettleUnderATenMillisecondLag) {
  // Kp = 4578 s⁻², Kv = 80 s⁻¹ through the same hold, with the lag and no lag inverse: the loop
  // is at the edge of stability (docs/ROBUSTNESS.md), still swinging after 0.4 s, while the
  // sampled-data design with the lag in it is inside the 2 % band after 0.12 s (above).
  const SampledGains paper{4578.0, 80.0, 0.0};
  const auto response = loop_response(paper, 0.0, 0.010);
  double late = 0.0;
  for (std::size_t k = 30; k < response.size(); ++k) late = std::max(late, std::abs(response[k]));
  EXPECT_GT(late, 0.3);
  EXPECT_GT(sampled_loop_pole_radius(paper, HeldLag{kSample_s, 0.0}, HeldLag{kSample_s, 0.010}), 0.97);
}

TEST(SampledDataDesign, PoleRadiusAnalysisAgreesWithTheFineSimulation) {
  const SampledDesign design = design_sampled_gains(kPaperSpec, HeldLag{kSample_s, 0.010}, 0.3);
  ASSERT_EQ(design.status, SampledDesignStatus::ok);
  for (const double plant_lag_s : {0.0, 0.010, 0.020, 0.040}) {
    const double radius =
        sampled_loop_pole_radius(design.gains, HeldLag{kSample_s, 0.010}, HeldLag{kSample_s, plant_lag_s});
    const auto response = loop_response(design.gains, 0.010, plant_lag_s);
    const bool decays = std::abs(response.back()) < 1e-2;
    EXPECT_EQ(radius < 1.0, decays) << "plant lag " << plant_lag_s << ": radius " << radius << ", e(40) "
                                    << response.back();
  }
}

TEST(SampledDataDesign, AnInvalidSpecificationOrPoleGivesNoGains) {
  EXPECT_EQ(design_sampled_gains(TransientSpec{1.5, 0.1}, HeldLag{kSample_s, 0.01}, 0.0).status,
            SampledDesignStatus::invalid);
  EXPECT_EQ(design_sampled_gains(kPaperSpec, HeldLag{0.0, 0.01}, 0.0).status, SampledDesignStatus::invalid);
  EXPECT_EQ(design_sampled_gains(kPaperSpec, HeldLag{kSample_s, 0.01}, 1.0).status, SampledDesignStatus::invalid);
}

}  // namespace
}  // namespace excavator::control
