// Without friction and without input, Eq. (2) is a conservative system: T + V must stay
// constant. Integrating it with classical RK4 at the plant's 1 ms subinterval for the 2 s of a
// dig checks D, C and G together (a C that is not the Christoffel form of D, or a G that is
// not ∂V/∂θ, shows up as drift). The plant, run frictionless under constant cylinder forces,
// must conserve T + V − Fᵀ·L(θ) likewise, which also ties Γ = dL/dθ to the work the cylinders do.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

#include "firmware/model/dynamics.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"
#include "firmware/model/inverse_kinematics.hpp"
#include "plant_sim/excavator_plant.hpp"
#include "tests/model/record_measurement.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::record_measurement;
using testing::reference_configuration;
using testing::reference_excavator;

constexpr double kStep_s = 0.001;  // the plant's subinterval
constexpr int kStepsIn2s = 2000;

ExcavatorParameters frictionless_excavator() {
  ExcavatorParameters p = reference_excavator();
  p.viscous_friction_Nms_rad.setZero();
  return p;
}

struct State {
  JointVector theta_rad = JointVector::Zero();
  JointVector theta_dot_rad_s = JointVector::Zero();
};

/// One classical RK4 step of the unforced (τ = 0) Eq. (2).
State rk4_step(const ExcavatorParameters& p, const State& s, double payload_kg, double h) {
  const auto accel = [&](const JointVector& theta, const JointVector& rate) {
    return forward_dynamics_rad_s2(p, theta, rate, JointVector::Zero(), payload_kg);
  };
  const JointVector k1q = s.theta_dot_rad_s;
  const JointVector k1v = accel(s.theta_rad, s.theta_dot_rad_s);
  const JointVector k2q = s.theta_dot_rad_s + 0.5 * h * k1v;
  const JointVector k2v = accel(s.theta_rad + 0.5 * h * k1q, k2q);
  const JointVector k3q = s.theta_dot_rad_s + 0.5 * h * k2v;
  const JointVector k3v = accel(s.theta_rad + 0.5 * h * k2q, k3q);
  const JointVector k4q = s.theta_dot_rad_s + h * k3v;
  const JointVector k4v = accel(s.theta_rad + h * k3q, k4q);
  State next;
  next.theta_rad = s.theta_rad + h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
  next.theta_dot_rad_s = s.theta_dot_rad_s + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  return next;
}

double total_energy_J(const ExcavatorParameters& p, const State& s, double payload_kg) {
  return kinetic_energy_J(p, s.theta_rad, s.theta_dot_rad_s, payload_kg) +
         potential_energy_J(p, s.theta_rad, payload_kg);
}

/// Smallest distance of any joint to its limits (negative: outside), rad.
double limit_margin_rad(const JointLimits& lim, const JointVector& theta) {
  return std::min((theta - lim.lower_rad).minCoeff(), (lim.upper_rad - theta).minCoeff());
}

// Gravity pulls the unforced boom down at ~2 rad/s², so no state at rest stays inside the
// 2 rad boom range for 2 s. A throw does: the boom rises for 1 s to an apex and falls back.
// By time reversal, that throw is the 1 s fall from rest at the apex, run backwards. The apex
// (boom 0.6 rad up, arm and bucket folded) was picked so that arm and bucket swing well inside
// their ranges too (≈ 0.4 rad margin); the test below asserts the margin at every step.
const JointVector kApex_rad(0.60, -2.25, -2.25);

State throw_that_peaks_at_the_apex(const ExcavatorParameters& p, double payload_kg) {
  State s;
  s.theta_rad = kApex_rad;
  for (int k = 0; k < kStepsIn2s / 2; ++k) s = rk4_step(p, s, payload_kg, kStep_s);
  s.theta_dot_rad_s = -s.theta_dot_rad_s;
  return s;
}

struct EnergyRun {
  double relative_drift = 0.0;  ///< max |E(t) − E(0)| / max T(t)
  double max_kinetic_J = 0.0;
  double min_margin_rad = 1e300;
  State at_1s;
};

EnergyRun run_unforced(const ExcavatorParameters& p, State s, double payload_kg) {
  EnergyRun run;
  const double e0 = total_energy_J(p, s, payload_kg);
  double max_error_J = 0.0;
  for (int k = 1; k <= kStepsIn2s; ++k) {
    s = rk4_step(p, s, payload_kg, kStep_s);
    max_error_J = std::max(max_error_J, std::abs(total_energy_J(p, s, payload_kg) - e0));
    run.max_kinetic_J = std::max(run.max_kinetic_J, kinetic_energy_J(p, s.theta_rad, s.theta_dot_rad_s, payload_kg));
    run.min_margin_rad = std::min(run.min_margin_rad, limit_margin_rad(p.joint_limits, s.theta_rad));
    if (k == kStepsIn2s / 2) run.at_1s = s;
  }
  // V's zero (the base frame's height) is arbitrary, so E(0) is no scale; the kinetic energy
  // the motion exchanges with the potential is.
  run.relative_drift = max_error_J / run.max_kinetic_J;
  return run;
}

void expect_conserved(double payload_kg) {
  const ExcavatorParameters p = frictionless_excavator();
  const State start = throw_that_peaks_at_the_apex(p, payload_kg);
  ASSERT_GT(start.theta_dot_rad_s.norm(), 1.0) << "the throw must move the chain substantially";
  const EnergyRun run = run_unforced(p, start, payload_kg);
  EXPECT_GT(run.min_margin_rad, 0.0) << "the motion left the joint limits (end stops would have been hit)";
  EXPECT_LT(run.relative_drift, 1e-6) << "max |ΔE| / max T over 2 s at 1 ms RK4, payload " << payload_kg << " kg";
  // Time reversal: the throw is back at the apex, at rest, after 1 s.
  EXPECT_LT((run.at_1s.theta_rad - kApex_rad).cwiseAbs().maxCoeff(), 1e-6) << run.at_1s.theta_rad.transpose();
  EXPECT_LT(run.at_1s.theta_dot_rad_s.cwiseAbs().maxCoeff(), 1e-6) << run.at_1s.theta_dot_rad_s.transpose();
  record_measurement("relative_energy_drift", run.relative_drift);
  record_measurement("max_kinetic_energy_J", run.max_kinetic_J);
  record_measurement("min_joint_limit_margin_rad", run.min_margin_rad);
}

TEST(EnergyConservation, FrictionlessUnforcedMotionDriftsLessThanOnePartPerMillionOver2sAt1msRk4) {
  expect_conserved(0.0);
}

TEST(EnergyConservation, FrictionlessUnforcedMotionWithAFullBucketIsConservedToo) {
  expect_conserved(0.9 * 1800.0);  // V_b of silty clay
}

TEST(EnergyConservation, FrictionIsTheOnlyLossAndItDissipates) {
  // With β back in, the energy must fall, and never rise, along the same throw.
  const ExcavatorParameters frictionless = frictionless_excavator();
  const ExcavatorParameters& p = reference_excavator();
  State s = throw_that_peaks_at_the_apex(frictionless, 0.0);
  double previous = total_energy_J(p, s, 0.0);
  const double start = previous;
  for (int k = 0; k < 200; ++k) {
    s = rk4_step(p, s, 0.0, kStep_s);
    const double e = total_energy_J(p, s, 0.0);
    ASSERT_LT(e, previous) << "energy rose at step " << k;
    previous = e;
  }
  EXPECT_LT(previous, start - 100.0);
}

// ---- The plant: the same conservation law with constant cylinder forces ----

TEST(EnergyConservation, FrictionlessPlantUnderConstantCylinderForcesConservesTotalEnergy) {
  // Constant forces F do work F·ΔL, so U = −Fᵀ·L(θ) is their potential and, with Γ = dL/dθ,
  // E = T + V − Fᵀ·L is conserved. F holds the machine at a digging pose θ*; started 0.05 rad
  // away from it the chain oscillates about θ* and stays far from its end stops.
  const config::DigConfiguration& c = reference_configuration();
  config::PlantConfig plant_config = c.plant;
  plant_config.model.viscous_friction_Nms_rad.setZero();
  plant_config.actuator = config::ActuatorKind::ideal;
  plant_config.encoder_resolution_rev = 0.0;
  plant_config.force_sensor_noise_N = 0.0;
  const ExcavatorParameters& p = plant_config.model;

  const IkResult pose = inverse_kinematics(p, PlaneVector(5.5, -1.0), -1.2);
  ASSERT_EQ(pose.status, IkStatus::ok);
  const JointVector theta_star = pose.theta_rad;
  const CylinderState cyl = cylinder_state(p.hydraulics, theta_star);
  ASSERT_TRUE(cyl.assembled);
  const JointVector g = rigid_body_terms(p, theta_star, JointVector::Zero(), 0.0).gravity_G_Nm;
  const CylinderForces holding_N = g.cwiseQuotient(cyl.moment_arm_m);
  CylinderForces within = holding_N;
  ASSERT_EQ(saturate_cylinder_forces(cylinder_force_limits(p.hydraulics), within), 0) << holding_N.transpose();

  SoilProfile no_soil;
  no_soil.kind = SoilKind::none;
  plant::ExcavatorPlant plant(plant_config, no_soil, kStep_s, theta_star + JointVector(0.05, -0.05, 0.05));
  plant.set_command(holding_N);
  const auto energy = [&] {
    const plant::MachineState& s = plant.state();
    return kinetic_energy_J(p, s.theta_rad, s.theta_dot_rad_s, 0.0) + potential_energy_J(p, s.theta_rad, 0.0) -
           holding_N.dot(cylinder_state(p.hydraulics, s.theta_rad).length_m);
  };
  const double e0 = energy();
  double max_error_J = 0.0;
  double max_kinetic_J = 0.0;
  for (int k = 0; k < kStepsIn2s; ++k) {
    plant.step();
    max_error_J = std::max(max_error_J, std::abs(energy() - e0));
    const plant::MachineState& s = plant.state();
    max_kinetic_J = std::max(max_kinetic_J, kinetic_energy_J(p, s.theta_rad, s.theta_dot_rad_s, 0.0));
  }
  EXPECT_EQ(plant.end_stop_hits(), 0U);
  ASSERT_GT(max_kinetic_J, 10.0) << "the chain must actually move";
  EXPECT_LT(max_error_J / max_kinetic_J, 1e-6) << "max |ΔE| " << max_error_J << " J, max T " << max_kinetic_J << " J";
  record_measurement("plant_relative_energy_drift", max_error_J / max_kinetic_J);
}

}  // namespace
}  // namespace excavator::model
