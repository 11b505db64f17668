#include "firmware/control/operator_assist.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/dynamics.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"

namespace excavator::control {

OperatorAssist::OperatorAssist(const model::ExcavatorParameters& nominal, const OperatorAssistSettings& settings)
    : nominal_(nominal),
      settings_(settings),
      limits_(model::cylinder_force_limits(nominal.hydraulics)),
      kp_1_s2_(settings.natural_frequency_rad_s * settings.natural_frequency_rad_s),
      kv_1_s_(2.0 * settings.damping_ratio * settings.natural_frequency_rad_s) {}

void OperatorAssist::start_at(const JointVector& theta_rad) {
  reference_rad_ = theta_rad;
  measurement_.theta_rad = theta_rad;
  measurement_.theta_dot_rad_s.setZero();
}

void OperatorAssist::observe(const hal::io::SensorReading& reading, std::int64_t tick) {
  const std::int64_t source = reading.source_tick >= 0 ? reading.source_tick : tick;
  if (have_previous_ && source <= previous_source_tick_) return;  // late or repeated: keep the last rate
  if (have_previous_) {
    const double elapsed_s = static_cast<double>(source - previous_source_tick_) * settings_.subinterval_s;
    measurement_.theta_dot_rad_s = (reading.theta_rad - measurement_.theta_rad) / elapsed_s;
  } else {
    measurement_.theta_dot_rad_s.setZero();
  }
  measurement_.theta_rad = reading.theta_rad;
  measurement_.bucket_force = reading.bucket_force;
  have_previous_ = true;
  previous_source_tick_ = source;
}

OperatorAssistOutput OperatorAssist::step(const JointVector& deflection) {
  OperatorAssistOutput out;
  out.reference_rad = reference_rad_;
  if (!deflection.allFinite() || !measurement_.theta_rad.allFinite() || !measurement_.theta_dot_rad_s.allFinite()) {
    out.status = ControlStatus::non_finite;
    return out;
  }
  const model::CylinderState cylinders = model::cylinder_state(nominal_.hydraulics, measurement_.theta_rad);
  if (!cylinders.assembled || (cylinders.moment_arm_m.array().abs() < kMinimumMomentArm_m).any()) {
    out.status = ControlStatus::actuator_singular;
    return out;
  }
  // The reference integrates the rate demand and stops at the joint limits: the operator
  // cannot ask the PD to push a joint into its end stop.
  const JointVector previous_reference_rad = reference_rad_;
  const JointVector demand_rad_s = deflection.cwiseMax(-1.0).cwiseMin(1.0).cwiseProduct(settings_.max_rate_rad_s);
  for (int i = 0; i < 3; ++i) {
    const double next = reference_rad_(i) + demand_rad_s(i) * settings_.sample_period_s;
    const double held = std::clamp(next, nominal_.joint_limits.lower_rad(i), nominal_.joint_limits.upper_rad(i));
    out.reference_rate_rad_s(i) = held == next ? demand_rad_s(i) : 0.0;
    reference_rad_(i) = held;
  }
  out.reference_rad = reference_rad_;

  // PD on the nominal inertia plus the nominal gravity torque, no payload: the assist does not
  // know what the bucket carries.
  const model::ConfigurationTrig trig = model::configuration_trig(measurement_.theta_rad, model::PairSines::omitted);
  const model::ChainCoefficients chain = model::chain_coefficients(nominal_, 0.0);
  const model::RigidBodyTerms body =
      model::rigid_body_terms(chain, trig, measurement_.theta_dot_rad_s, model::CoriolisModel::neglected);
  const JointVector pd_rad_s2 = kp_1_s2_ * (reference_rad_ - measurement_.theta_rad) +
                                kv_1_s_ * (out.reference_rate_rad_s - measurement_.theta_dot_rad_s);
  out.torque_Nm = body.gravity_G_Nm;
  out.torque_Nm.noalias() += body.inertia_D * pd_rad_s2;
  out.command_N = out.torque_Nm.cwiseQuotient(cylinders.moment_arm_m);  // Γ is diagonal
  if (!out.command_N.allFinite()) {
    out.status = ControlStatus::non_finite;
    out.command_N.setZero();
    reference_rad_ = previous_reference_rad;  // a failed sample does not move the reference
    out.reference_rad = reference_rad_;
    out.reference_rate_rad_s.setZero();
    return out;
  }
  out.saturated_cylinders = model::saturate_cylinder_forces(limits_, out.command_N);
  return out;
}

}  // namespace excavator::control
