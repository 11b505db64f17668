// The lag inverse on the force command (firmware/control/lag_compensator.hpp) against a fine
// integration of the cylinders' pressure lag, F' = (u − F)/T, that shares no code with it.
#include <cmath>
#include <gtest/gtest.h>

#include "firmware/control/lag_compensator.hpp"

namespace excavator::control {
namespace {

constexpr double kSample_s = 0.01;

model::CylinderForceLimits wide_limits() {
  model::CylinderForceLimits l;
  l.push_N.setConstant(1e6);
  l.pull_N.setConstant(1e6);
  return l;
}

// The force after one held sample, 100,000 Euler steps.
model::CylinderForces lagged(model::CylinderForces force, const model::CylinderForces& command, double t_s) {
  const int steps = 100000;
  const double dt = kSample_s / steps;
  for (int i = 0; i < steps; ++i) force += dt * (command - force) / t_s;
  return force;
}

TEST(LagCompensator, TheForceReachesEachSamplesTargetAtItsEnd) {
  const double t_s = 0.010;
  LagCompensator compensator(HeldLag{kSample_s, t_s});
  model::CylinderForces plant = model::CylinderForces::Zero();
  const model::CylinderForces targets[] = {{1e4, -2e4, 5e3}, {1.2e4, -1.5e4, 5e3}, {0.0, 0.0, 0.0}};
  for (const model::CylinderForces& target : targets) {
    model::CylinderForces command;
    EXPECT_EQ(compensator.command_for(target, wide_limits(), command), 0);
    plant = lagged(plant, command, t_s);
    EXPECT_LT((plant - target).cwiseAbs().maxCoeff(), 1e-3 * 2e4) << "after " << target.transpose();
    EXPECT_LT((compensator.modelled_force_N() - plant).cwiseAbs().maxCoeff(), 1e-3 * 2e4);
  }
}

TEST(LagCompensator, FromRestTheFirstCommandIsTheTargetOverOneMinusBeta) {
  LagCompensator compensator(HeldLag{kSample_s, 0.010});
  model::CylinderForces command;
  (void)compensator.command_for(model::CylinderForces(1000.0, -1000.0, 0.0), wide_limits(), command);
  EXPECT_NEAR(command(0), 1000.0 / (1.0 - std::exp(-1.0)), 1e-9);  // 1582 N
  EXPECT_NEAR(command(1), -1000.0 / (1.0 - std::exp(-1.0)), 1e-9);
  EXPECT_EQ(command(2), 0.0);
}

TEST(LagCompensator, WithoutLagTheCommandIsTheTarget) {
  LagCompensator compensator(HeldLag{kSample_s, 0.0});
  model::CylinderForces command;
  const model::CylinderForces target(3e4, -7e3, 1.0);
  (void)compensator.command_for(target, wide_limits(), command);
  EXPECT_EQ(command, target);
}

TEST(LagCompensator, ASaturatedCommandIsCountedAndTheModelFollowsWhatWasSent) {
  LagCompensator compensator(HeldLag{kSample_s, 0.030});
  model::CylinderForceLimits limits = wide_limits();
  limits.push_N(0) = 5e4;
  model::CylinderForces command;
  EXPECT_EQ(compensator.command_for(model::CylinderForces(4e4, 0.0, 0.0), limits, command), 1);
  EXPECT_EQ(command(0), 5e4);
  const double beta = std::exp(-1.0 / 3.0);
  EXPECT_NEAR(compensator.modelled_force_N()(0), (1.0 - beta) * 5e4, 1e-6);
}

}  // namespace
}  // namespace excavator::control
