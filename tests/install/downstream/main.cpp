// A downstream program built against the installed package (find_package(Excavator)): forward
// kinematics, the paper's gain design, one step of the digging controller and the bus CRC,
// each checked against a value computed here by hand. Exit 0 when all agree, 1 otherwise.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <span>

#include "firmware/control/digging_controller.hpp"
#include "firmware/control/gain_design.hpp"
#include "firmware/model/kinematics.hpp"
#include "hal/protocol/crc8_sae_j1850.hpp"
#include "hal/protocol/excavator_messages.hpp"

namespace {

using excavator::model::ExcavatorParameters;
using excavator::model::JointVector;

int failures = 0;

void expect_near(const char* what, double got, double expected, double tolerance) {
  const bool ok = std::abs(got - expected) <= tolerance;
  std::printf("%s %-44s %.12g (expected %.12g +- %.1g)\n", ok ? "ok  " : "FAIL", what, got, expected, tolerance);
  if (!ok) ++failures;
}

// The default machine of config/default.toml ([model]), written out: the package ships no
// configuration loader, a downstream project brings its own parameters.
ExcavatorParameters default_machine() {
  ExcavatorParameters p;
  p.swing_offset_a1_m = 0.25;
  p.gravity_m_s2 = 9.81;
  p.boom = {5.16, 1566.0, 2.58, 3800.0};
  p.arm = {2.59, 735.0, 1.00, 450.0};
  p.bucket = {1.33, 432.0, 0.60, 60.0};
  p.viscous_friction_Nms_rad = JointVector(5000.0, 3000.0, 1000.0);
  p.joint_limits.lower_rad = JointVector(-1.0, -2.7, -2.8);
  p.joint_limits.upper_rad = JointVector(1.0, -0.4, 0.5);
  p.hydraulics.system_pressure_Pa = 350e5;
  p.hydraulics.boom = {2, 0.120, 0.085};
  p.hydraulics.arm = {1, 0.140, 0.100};
  p.hydraulics.bucket = {1, 0.120, 0.085};
  p.hydraulics.boom_geometry = {1.00, 3.00, 1.23};
  p.hydraulics.arm_geometry = {2.95, 0.90, 0.09};
  p.hydraulics.bucket_linkage.bucket_pin_radius_m = 0.32;
  p.hydraulics.bucket_linkage.bucket_pin_angle_rad = 1.55;
  p.hydraulics.bucket_linkage.rocker_pivot_m = {-0.12, -0.18};
  p.hydraulics.bucket_linkage.rocker_length_m = 0.69;
  p.hydraulics.bucket_linkage.coupler_length_m = 0.48;
  p.hydraulics.bucket_linkage.cylinder_base_m = {-2.33, 0.46};
  p.hydraulics.bucket_linkage.assembly_branch = 1.0;
  p.bucket_attack_offset_rad = 0.5;
  p.bucket_width_m = 1.0;
  p.bucket_volume_m3 = 0.9;
  return p;
}

}  // namespace

int main() {
  namespace control = excavator::control;
  namespace model = excavator::model;
  const ExcavatorParameters machine = default_machine();

  // Boom straight up, arm level, bucket hanging down: the tip is at x = a1 + a3, z = a2 - a4.
  const double half_pi = std::numbers::pi / 2.0;
  const model::PlaneVector tip = model::tip_position_m(machine, JointVector(half_pi, -half_pi, -half_pi));
  expect_near("tip x, boom up, arm level, bucket down (m)", tip.x(), 0.25 + 2.59, 1e-12);
  expect_near("tip z, boom up, arm level, bucket down (m)", tip.y(), 5.16 - 1.33, 1e-12);

  // The paper's gains: 10 % overshoot, 0.1 s settling -> zeta = 0.5912, omega_n = 67.66 rad/s.
  const control::GainDesign design = control::design_pd_gains({0.10, 0.1});
  expect_near("gain design status ok (0)", static_cast<double>(design.status), 0.0, 0.0);
  expect_near("damping ratio (paper: 0.5912)", design.gains.damping_ratio, 0.5912, 5e-5);
  expect_near("natural frequency, rad/s (paper: 67.66)", design.gains.natural_frequency_rad_s, 67.66, 5e-3);

  // One controller step at rest on the plan, no soil: no error, so the command is the
  // feedforward alone and must hold the machine against gravity, Gamma(theta)*u = G(theta).
  // G by hand from the potential energy g * sum(m * z) of masses on the link lines.
  control::ControllerSettings settings;
  settings.gains.kp_1_s2 = JointVector::Constant(design.gains.kp_1_s2);
  settings.gains.kv_1_s = JointVector::Constant(design.gains.kv_1_s);
  settings.gains.kf = JointVector::Constant(-1.0);
  const control::DiggingController controller(machine, settings);
  control::TrajectorySample at_rest;
  at_rest.theta_rad = JointVector(0.3, -1.5, -1.2);
  control::JointMeasurement measured;
  measured.theta_rad = at_rest.theta_rad;
  const control::ControlOutput out = controller.step(at_rest, measured);

  const double phi2 = 0.3, phi3 = 0.3 - 1.5, phi4 = 0.3 - 1.5 - 1.2;
  const double moment2_kg_m = 1566.0 * 2.58 + (735.0 + 432.0) * 5.16;
  const double moment3_kg_m = 735.0 * 1.00 + 432.0 * 2.59;
  const double moment4_kg_m = 432.0 * 0.60;
  const double g4 = 9.81 * moment4_kg_m * std::cos(phi4);
  const double g3 = 9.81 * moment3_kg_m * std::cos(phi3) + g4;
  const double g2 = 9.81 * moment2_kg_m * std::cos(phi2) + g3;
  expect_near("controller status ok (0)", static_cast<double>(out.status), 0.0, 0.0);
  expect_near("saturated cylinders", out.saturated_cylinders, 0.0, 0.0);
  expect_near("commanded torque, boom (N m) = G2", out.commanded_torque_Nm(0), g2, 1e-9 * std::abs(g2));
  expect_near("commanded torque, arm (N m) = G3", out.commanded_torque_Nm(1), g3, 1e-9 * std::abs(g3));
  expect_near("commanded torque, bucket (N m) = G4", out.commanded_torque_Nm(2), g4, 1e-9 * std::abs(g4));

  // The bus checksum's standard check value, and a frame identifier from the generated codec.
  const std::uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  expect_near("CRC-8 SAE J1850 of \"123456789\" (0x4B)", hal::protocol::crc8_sae_j1850(digits), 0x4B, 0.0);
  expect_near("CylinderCommand identifier (DBC: 0x100)", hal::protocol::CylinderCommand::kId, 0x100, 0.0);

  std::printf("%s\n", failures == 0 ? "downstream: all checks passed" : "downstream: FAILED");
  return failures == 0 ? 0 : 1;
}
