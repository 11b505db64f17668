// The robust law's extended-state observer (firmware/control/velocity_observer.hpp): its rate
// from coarse encoders against the backward difference the paper's law uses, and its
// disturbance estimate against a known extra acceleration.
#include <Eigen/LU>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

#include "firmware/control/velocity_observer.hpp"

namespace excavator::control {
namespace {

constexpr double kSubinterval_s = 0.001;
const double kCount_rad = 2.0 * std::numbers::pi / 65536.0;  // 2^-16 rev

double quantised(double theta_rad) { return std::round(theta_rad / kCount_rad) * kCount_rad; }

TEST(VelocityObserver, ThreePolesAtTheBandwidthGiveTheAckermannGains) {
  // The estimation error evolves by (I − L·C)·Φ, whose characteristic polynomial must be
  // (z − z0)³: its trace, principal minors and determinant are 3·z0, 3·z0² and z0³.
  const VelocityObserver observer(kSubinterval_s, 300.0);
  const double z0 = std::exp(-0.3);
  const double h = kSubinterval_s;
  const Eigen::Vector3d l = observer.gain();
  Eigen::Matrix3d phi;
  phi << 1.0, h, 0.5 * h * h, 0.0, 1.0, h, 0.0, 0.0, 1.0;
  Eigen::Matrix3d lc = Eigen::Matrix3d::Zero();
  lc.col(0) = l;
  const Eigen::Matrix3d a = (Eigen::Matrix3d::Identity() - lc) * phi;
  // Coefficients of det(zI − A) = z³ − tr(A) z² + (sum of principal 2×2 minors) z − det(A).
  const double minors = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0) + a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0) +
                        a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  EXPECT_NEAR(a.trace(), 3.0 * z0, 1e-9);
  EXPECT_NEAR(minors, 3.0 * z0 * z0, 1e-9);
  EXPECT_NEAR(a.determinant(), z0 * z0 * z0, 1e-9);
}

TEST(VelocityObserver, RateFromTwoToTheMinusSixteenRevEncodersIsFourTimesQuieterThanTheBackwardDifference) {
  VelocityObserver observer(kSubinterval_s, 300.0);
  const double rate_rad_s = 0.37;  // a steady joint rate, between counts most of the time
  observer.reset(model::JointVector::Constant(quantised(0.1)));
  double observer_sq = 0.0;
  double difference_sq = 0.0;
  int n = 0;
  double previous = quantised(0.1);
  for (int tick = 1; tick <= 2000; ++tick) {
    const double y = quantised(0.1 + rate_rad_s * tick * kSubinterval_s);
    observer.update(model::JointVector::Constant(y), 1, model::JointVector::Zero());
    const double difference = (y - previous) / kSubinterval_s;
    previous = y;
    if (tick > 500) {  // after the start-up transient (0.5 s)
      observer_sq += std::pow(observer.theta_dot_rad_s()(0) - rate_rad_s, 2);
      difference_sq += std::pow(difference - rate_rad_s, 2);
      ++n;
    }
  }
  const double observer_rms = std::sqrt(observer_sq / n);
  const double difference_rms = std::sqrt(difference_sq / n);
  EXPECT_GT(difference_rms, 0.03) << "one count in 1 ms reads as 0.096 rad/s";
  EXPECT_LT(observer_rms, 0.01) << "rad/s";
  EXPECT_LT(observer_rms, 0.25 * difference_rms) << "observer " << observer_rms << ", difference " << difference_rms;
}

TEST(VelocityObserver, AnUnmodelledConstantAccelerationIsEstimatedAsTheDisturbance) {
  VelocityObserver observer(kSubinterval_s, 300.0);
  observer.reset(model::JointVector::Zero());
  const double commanded = 1.0;
  const double extra = -2.5;  // what a wrong mass would add
  for (int tick = 1; tick <= 200; ++tick) {
    const double t = tick * kSubinterval_s;
    observer.update(model::JointVector::Constant(0.5 * (commanded + extra) * t * t), 1,
                    model::JointVector::Constant(commanded));
  }
  EXPECT_NEAR(observer.disturbance_rad_s2()(1), extra, 1e-3);
  EXPECT_NEAR(observer.theta_dot_rad_s()(2), (commanded + extra) * 0.2, 1e-4);
}

TEST(VelocityObserver, ReadingsSeveralSubintervalsApartArePredictedAcross) {
  VelocityObserver every(kSubinterval_s, 300.0);
  VelocityObserver gaps(kSubinterval_s, 300.0);
  every.reset(model::JointVector::Zero());
  gaps.reset(model::JointVector::Zero());
  for (int tick = 1; tick <= 300; ++tick) {
    const model::JointVector y = model::JointVector::Constant(0.2 * tick * kSubinterval_s);
    every.update(y, 1, model::JointVector::Zero());
    if (tick % 3 == 0) gaps.update(y, 3, model::JointVector::Zero());
  }
  EXPECT_NEAR(every.theta_dot_rad_s()(0), 0.2, 1e-6);
  EXPECT_NEAR(gaps.theta_dot_rad_s()(0), 0.2, 1e-4);
}

}  // namespace
}  // namespace excavator::control
