// The operator assist (firmware/control/operator_assist.hpp) against hand-computed
// expectations: at rest with the levers centred it commands exactly the gravity torque (the
// gradient of the potential energy, computed here by finite differences, not by the model's G),
// so the machine holds its pose; a full deflection is the joint's maximum rate, which the
// machine then reaches; the reference stops at the joint limits; bad input is refused.
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <vector>

#include "firmware/config/config_file.hpp"
#include "firmware/control/operator_assist.hpp"
#include "firmware/model/dynamics.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"
#include "plant_sim/excavator_plant.hpp"

namespace excavator::control {
namespace {

// The planned stroke's start pose: the tip at (6.50, -1.50) m (config/default.toml).
const JointVector kStartPose(0.32815981133821204, -1.1487857281155145, -1.0559702961120336);

struct Fixture {
  config::DigConfiguration cfg = config::load_dig_configuration(std::nullopt);
  OperatorAssistSettings settings() const {
    OperatorAssistSettings s;
    s.max_rate_rad_s = cfg.teleop.max_rate_rad_s;
    s.natural_frequency_rad_s = cfg.teleop.natural_frequency_rad_s;
    s.damping_ratio = cfg.teleop.damping_ratio;
    s.sample_period_s = cfg.timing.sample_period_s;
    s.subinterval_s = cfg.timing.subinterval_s;
    return s;
  }
};

// ∂V/∂θ_i by central differences of the potential energy, N·m.
JointVector gravity_by_energy_gradient(const model::ExcavatorParameters& p, const JointVector& theta_rad) {
  constexpr double kStep_rad = 1e-6;
  JointVector g;
  for (int i = 0; i < 3; ++i) {
    JointVector up = theta_rad;
    JointVector down = theta_rad;
    up(i) += kStep_rad;
    down(i) -= kStep_rad;
    g(i) = (model::potential_energy_J(p, up, 0.0) - model::potential_energy_J(p, down, 0.0)) / (2.0 * kStep_rad);
  }
  return g;
}

// The assist against the simulated machine in free air for `seconds`, the levers at
// `deflection`; returns the machine's true pose at every subinterval.
std::vector<JointVector> run_free_air(const config::DigConfiguration& cfg, const JointVector& start,
                                      const JointVector& deflection, double seconds) {
  plant::ExcavatorPlant machine(cfg.plant, config::plant_soil(cfg.soil, config::Scenario::free),
                                cfg.timing.subinterval_s, start);
  OperatorAssistSettings s;
  s.max_rate_rad_s = cfg.teleop.max_rate_rad_s;
  s.natural_frequency_rad_s = cfg.teleop.natural_frequency_rad_s;
  s.damping_ratio = cfg.teleop.damping_ratio;
  s.sample_period_s = cfg.timing.sample_period_s;
  s.subinterval_s = cfg.timing.subinterval_s;
  OperatorAssist assist(cfg.nominal, s);
  assist.start_at(start);
  const int per_sample = cfg.timing.subintervals_per_sample();
  const auto ticks = static_cast<std::int64_t>(std::llround(seconds / cfg.timing.subinterval_s));
  std::vector<JointVector> poses;
  for (std::int64_t tick = 0; tick < ticks; ++tick) {
    hal::io::SensorReading reading = machine.sensors();
    reading.source_tick = tick;
    assist.observe(reading, tick);
    if (tick % per_sample == 0) {
      const OperatorAssistOutput out = assist.step(deflection);
      EXPECT_EQ(out.status, ControlStatus::ok) << "at tick " << tick;
      machine.set_command(out.command_N);
    }
    machine.step();
    poses.push_back(machine.state().theta_rad);
  }
  return poses;
}

TEST(OperatorAssist, CentredLeversAtRestCommandTheGravityTorque) {
  Fixture f;
  OperatorAssist assist(f.cfg.nominal, f.settings());
  assist.start_at(kStartPose);
  const OperatorAssistOutput out = assist.step(JointVector::Zero());
  ASSERT_EQ(out.status, ControlStatus::ok);
  const JointVector expected_Nm = gravity_by_energy_gradient(f.cfg.nominal, kStartPose);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.torque_Nm(i), expected_Nm(i), 1e-5 * std::abs(expected_Nm(i)) + 1.0) << "joint " << i + 2;
  }
  // The cylinder forces give that torque through the moment arms: u = τ / Γ.
  const model::CylinderState cyl = model::cylinder_state(f.cfg.nominal.hydraulics, kStartPose);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.command_N(i) * cyl.moment_arm_m(i), out.torque_Nm(i), 1e-6 * 1e5);
  EXPECT_EQ(out.reference_rad, kStartPose);
  EXPECT_EQ(out.reference_rate_rad_s, JointVector::Zero());
}

TEST(OperatorAssist, CentredLeversHoldThePoseAgainstGravity) {
  Fixture f;
  // Exact encoders: the plant's model is the nominal one, the gravity torque is exact, nothing
  // moves.
  config::DigConfiguration exact = f.cfg;
  exact.plant.encoder_resolution_rev = 0.0;
  for (const JointVector& pose : run_free_air(exact, kStartPose, JointVector::Zero(), 2.0)) {
    ASSERT_LT((pose - kStartPose).cwiseAbs().maxCoeff(), 1e-9);
  }
  // The default 2^-20-rev encoders (6.0 µrad): the rate is a 1-ms difference of them, ±6 mrad/s
  // of noise, which Kv = 2ζωn = 60 /s turns into ±0.36 rad/s² held for 10 ms: the pose jitters
  // by some 1e-4 rad around the start, and does not drift from it.
  const std::vector<JointVector> poses = run_free_air(f.cfg, kStartPose, JointVector::Zero(), 2.0);
  JointVector mean = JointVector::Zero();
  for (std::size_t i = 1000; i < poses.size(); ++i) {
    EXPECT_LT((poses[i] - kStartPose).cwiseAbs().maxCoeff(), 3e-4) << "at subinterval " << i;
    mean += poses[i];
  }
  mean /= static_cast<double>(poses.size() - 1000);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mean(i), kStartPose(i), 3e-5) << "joint " << i + 2;
}

TEST(OperatorAssist, AFullDeflectionIsTheMaximumRate) {
  Fixture f;
  const JointVector max_rate = f.cfg.teleop.max_rate_rad_s;  // 0.25, 0.40, 0.80 rad/s
  ASSERT_EQ(max_rate, JointVector(0.25, 0.40, 0.80));
  for (int j = 0; j < 3; ++j) {
    OperatorAssist assist(f.cfg.nominal, f.settings());
    assist.start_at(kStartPose);
    JointVector lever = JointVector::Zero();
    lever(j) = 2.0;  // beyond full travel: clamped to 1
    const OperatorAssistOutput first = assist.step(lever);
    EXPECT_EQ(first.reference_rate_rad_s(j), max_rate(j));
    EXPECT_DOUBLE_EQ(first.reference_rad(j), kStartPose(j) + max_rate(j) * 0.01);

    // The machine reaches that rate: from 0.5 s to 1 s (15 to 30 time constants 1/ωn of the
    // PD) it moves at it within 1 %.
    lever(j) = 1.0;
    const std::vector<JointVector> poses = run_free_air(f.cfg, kStartPose, lever, 1.0);
    const double rate = (poses[999](j) - poses[499](j)) / 0.5;
    EXPECT_NEAR(rate, max_rate(j), 0.01 * max_rate(j)) << "joint " << j + 2;
  }
}

TEST(OperatorAssist, TheReferenceStopsAtTheJointLimit) {
  Fixture f;
  OperatorAssist assist(f.cfg.nominal, f.settings());
  const JointVector near_limit(0.999, -1.2, -1.0);  // θ2's upper limit is 1.0 rad
  assist.start_at(near_limit);
  OperatorAssistOutput out;
  for (int k = 0; k < 3; ++k) out = assist.step(JointVector(1.0, 0.0, 0.0));
  EXPECT_EQ(out.reference_rad(0), 1.0);
  EXPECT_EQ(out.reference_rate_rad_s(0), 0.0);
}

TEST(OperatorAssist, ANonFiniteDeflectionIsRefusedWithAZeroCommand) {
  Fixture f;
  OperatorAssist assist(f.cfg.nominal, f.settings());
  assist.start_at(kStartPose);
  const OperatorAssistOutput out = assist.step(JointVector(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_EQ(out.status, ControlStatus::non_finite);
  EXPECT_EQ(out.command_N, model::CylinderForces::Zero());
  EXPECT_EQ(assist.reference_rad(), kStartPose);
}

}  // namespace
}  // namespace excavator::control
