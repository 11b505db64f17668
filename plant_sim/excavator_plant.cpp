#include "plant_sim/excavator_plant.hpp"

#include <cmath>
#include <numbers>

#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/dynamics.hpp"
#include "firmware/model/kinematics.hpp"

namespace excavator::plant {

ExcavatorPlant::ExcavatorPlant(const config::PlantConfig& config, const model::SoilProfile& soil, double subinterval_s,
                               const JointVector& initial_theta_rad)
    : config_(config),
      soil_(soil),
      bucket_{config.model.bucket_width_m, config.model.bucket_volume_m3},
      limits_(model::cylinder_force_limits(config.model.hydraulics)),
      geometry_trig_(model::geometry_trig(config.model)),
      subinterval_s_(subinterval_s),
      noise_rng_(config.noise_seed),
      noise_(0.0, 1.0) {
  if (config.soil.set) {
    // The true soil of [plant.soil.*] (equal to [soil.*] unless the configuration overlays it).
    soil_.top = config.soil.silty_clay;
    soil_.lower = config.soil.lower_layer;
  }
  state_.theta_rad = initial_theta_rad;
  update_pose();
  model::advance_cut(soil_, bucket_, cut_, tip_m_);
  update_soil_reaction();
}

void ExcavatorPlant::set_command(const CylinderForces& command_N) {
  // Saturated once here rather than in every RK4 stage: the same clamp of the same values.
  saturated_command_N_ = command_N;
  model::saturate_cylinder_forces(limits_, saturated_command_N_);
}

CylinderForces ExcavatorPlant::force_acting(const MachineState& s) const {
  if (config_.actuator == config::ActuatorKind::ideal) return saturated_command_N_;
  CylinderForces f = s.actuator_force_N;
  model::saturate_cylinder_forces(limits_, f);
  return f;
}

CylinderForces ExcavatorPlant::applied_force_N() const { return force_acting(state_); }

JointVector ExcavatorPlant::applied_torque_Nm() const {
  return model::cylinder_state(config_.model.hydraulics, state_.theta_rad).moment_arm_m.cwiseProduct(applied_force_N());
}

ExcavatorPlant::Derivative ExcavatorPlant::derivative(const MachineState& s, const model::LinkAngleTrig& link,
                                                      const model::ChainCoefficients& chain) const {
  const model::ExcavatorParameters& p = config_.model;
  const model::ConfigurationTrig trig{link, model::link_pair_trig(link, model::PairSines::computed)};
  const model::CylinderState cylinders =
      model::cylinder_state(p.hydraulics, model::pin_angle_trig(geometry_trig_, trig));
  JointVector torque = cylinders.moment_arm_m.cwiseProduct(force_acting(s));
  torque.noalias() += model::tip_jacobian(p, link).transpose() * reaction_.force_on_tip_N;
  Derivative d;
  d.theta_dot_rad_s = s.theta_dot_rad_s;
  d.theta_ddot_rad_s2 = model::forward_dynamics_rad_s2(p, chain, trig, s.theta_dot_rad_s, torque);
  if (config_.actuator == config::ActuatorKind::first_order) {
    d.force_rate_N_s = (saturated_command_N_ - s.actuator_force_N) / config_.actuator_time_constant_s;
  } else {
    d.force_rate_N_s.setZero();
  }
  return d;
}

void ExcavatorPlant::update_pose() {
  pose_link_ = model::link_angle_trig(state_.theta_rad);
  tip_m_ = model::tip_position_m(config_.model, pose_link_);
  cutting_direction_ = model::bucket_cutting_direction(pose_link_, geometry_trig_);
}

void ExcavatorPlant::update_soil_reaction() {
  reaction_ = model::soil_reaction(soil_, bucket_, config_.model.gravity_m_s2, cut_, tip_m_, cutting_direction_);
}

void ExcavatorPlant::step() {
  ++steps_;
  if (locked_) {
    // Load-holding valves closed: the cylinders are rigid, the joints cannot move.
    update_soil_reaction();
    return;
  }
  const double h = subinterval_s_;
  auto advanced = [](const MachineState& s, const Derivative& d, double dt) {
    MachineState out;
    out.theta_rad = s.theta_rad + dt * d.theta_dot_rad_s;
    out.theta_dot_rad_s = s.theta_dot_rad_s + dt * d.theta_ddot_rad_s2;
    out.actuator_force_N = s.actuator_force_N + dt * d.force_rate_N_s;
    return out;
  };
  // The soil in the bucket is held through the subinterval, and with it the chain's coefficients.
  const model::ChainCoefficients chain = model::chain_coefficients(config_.model, cut_.mass_kg);
  // The stages lie h·θ̇ (about 1e-3 rad) from the start: their tables are turned from its table.
  auto derivative_at = [&](const MachineState& s) {
    return derivative(s, model::link_angle_trig_near(pose_link_, s.theta_rad), chain);
  };
  const Derivative k1 = derivative(state_, pose_link_, chain);  // the table of the pose the last step reached
  const Derivative k2 = derivative_at(advanced(state_, k1, 0.5 * h));
  const Derivative k3 = derivative_at(advanced(state_, k2, 0.5 * h));
  const Derivative k4 = derivative_at(advanced(state_, k3, h));
  const double w = h / 6.0;
  state_.theta_rad +=
      w * (k1.theta_dot_rad_s + 2.0 * k2.theta_dot_rad_s + 2.0 * k3.theta_dot_rad_s + k4.theta_dot_rad_s);
  state_.theta_dot_rad_s +=
      w * (k1.theta_ddot_rad_s2 + 2.0 * k2.theta_ddot_rad_s2 + 2.0 * k3.theta_ddot_rad_s2 + k4.theta_ddot_rad_s2);
  state_.actuator_force_N +=
      w * (k1.force_rate_N_s + 2.0 * k2.force_rate_N_s + 2.0 * k3.force_rate_N_s + k4.force_rate_N_s);

  // End stops: a joint that reaches its limit stays on it and loses the velocity into it.
  const model::JointLimits& limits = config_.model.joint_limits;
  bool on_stop = false;
  for (int i = 0; i < model::kJoints; ++i) {
    if (state_.theta_rad(i) < limits.lower_rad(i)) {
      state_.theta_rad(i) = limits.lower_rad(i);
      state_.theta_dot_rad_s(i) = std::max(state_.theta_dot_rad_s(i), 0.0);
      on_stop = true;
    } else if (state_.theta_rad(i) > limits.upper_rad(i)) {
      state_.theta_rad(i) = limits.upper_rad(i);
      state_.theta_dot_rad_s(i) = std::min(state_.theta_dot_rad_s(i), 0.0);
      on_stop = true;
    }
  }
  if (on_stop) ++end_stop_hits_;

  update_pose();
  model::advance_cut(soil_, bucket_, cut_, tip_m_);
  update_soil_reaction();
}

hal::io::SensorReading ExcavatorPlant::sensors() {
  hal::io::SensorReading s;
  const double step_rad = 2.0 * std::numbers::pi * config_.encoder_resolution_rev;
  for (int i = 0; i < model::kJoints; ++i) {
    s.theta_rad(i) = step_rad > 0.0 ? std::round(state_.theta_rad(i) / step_rad) * step_rad : state_.theta_rad(i);
  }
  hal::io::SensorForce f = model::tip_force_to_sensor(reaction_.force_on_tip_N, cutting_direction_);
  if (config_.force_sensor_noise_N > 0.0) {
    f.tangential_N += config_.force_sensor_noise_N * noise_(noise_rng_);
    f.normal_N += config_.force_sensor_noise_N * noise_(noise_rng_);
  }
  s.bucket_force = f;
  return s;
}

}  // namespace excavator::plant
