#include "firmware/control/robust_dig_law.hpp"

#include <cmath>

namespace excavator::control {
namespace {

SampledGains designed_gains(const RobustLawSettings& s, const HeldLag& lag) {
  const SampledDesign design =
      design_sampled_gains(TransientSpec{s.overshoot_fraction, s.settling_time_s}, lag, s.actuator_pole_z);
  return design.status == SampledDesignStatus::ok ? design.gains : SampledGains{};
}

// The plan between two samples, a fraction `f` of the way from `a` to `b`.
TrajectorySample between(const TrajectorySample& a, const TrajectorySample& b, double f) {
  TrajectorySample s = a;
  s.time_s += f * (b.time_s - a.time_s);
  s.theta_rad += f * (b.theta_rad - a.theta_rad);
  s.theta_dot_rad_s += f * (b.theta_dot_rad_s - a.theta_dot_rad_s);
  s.theta_ddot_rad_s2 += f * (b.theta_ddot_rad_s2 - a.theta_ddot_rad_s2);
  s.tip_m += f * (b.tip_m - a.tip_m);
  s.bucket_angle_rad += f * (b.bucket_angle_rad - a.bucket_angle_rad);
  s.expected_force_on_tip_N += f * (b.expected_force_on_tip_N - a.expected_force_on_tip_N);
  s.expected_soil_volume_m3 += f * (b.expected_soil_volume_m3 - a.expected_soil_volume_m3);
  s.expected_payload_kg += f * (b.expected_payload_kg - a.expected_payload_kg);
  return s;
}

// The plan at a fractional sample index: `rest` before sample 0 (the hold), the plan's rest
// pose past its end, linear between samples.
TrajectorySample plan_point(const DesiredTrajectory& plan, const TrajectorySample& rest, double index) {
  const double lower = std::floor(index);
  const double f = index - lower;
  const auto at = [&](double k) -> const TrajectorySample& {
    return k < 0.0 ? rest : plan.at(static_cast<std::size_t>(k));
  };
  return between(at(lower), at(lower + 1.0), f);
}

}  // namespace

RobustDigLaw::RobustDigLaw(const DiggingController& controller, int subintervals_per_sample, double subinterval_s)
    : controller_(controller),
      lag_{static_cast<double>(subintervals_per_sample) * subinterval_s,
           controller.settings().robust.actuator_time_constant_s},
      subinterval_s_(subinterval_s),
      gains_(designed_gains(controller.settings().robust, lag_)),
      observer_(subinterval_s, controller.settings().robust.observer_bandwidth_rad_s),
      compensator_(lag_) {
  if (lag_.sample_period_s > 0.0) feedforward_lead_ = 1.5 - ramp_first_integral_s(lag_) / lag_.sample_period_s;
  const double tau = controller.settings().robust.force_filter_time_constant_s;
  if (tau > 0.0 && subinterval_s > 0.0) force_filter_gain_ = 1.0 - std::exp(-subinterval_s / tau);
  const double tau_d = controller.settings().robust.disturbance_filter_time_constant_s;
  if (tau_d > 0.0 && lag_.sample_period_s > 0.0)
    disturbance_filter_gain_ = 1.0 - std::exp(-lag_.sample_period_s / tau_d);
}

void RobustDigLaw::on_reading(const hal::io::SensorReading& reading, int subintervals, int subinterval_in_sample,
                              JointMeasurement& measurement) {
  if (subintervals <= 0) {
    observer_.reset(reading.theta_rad);
    filtered_force_ = reading.bucket_force;
  } else {
    const double t0 = static_cast<double>(subinterval_in_sample) * subinterval_s_;
    const double s = ramp_fraction(lag_, t0, t0 + subinterval_s_);
    const model::JointVector commanded = previous_accel_rad_s2_ + s * (accel_rad_s2_ - previous_accel_rad_s2_);
    observer_.update(reading.theta_rad, subintervals, commanded);
    filtered_force_.tangential_N +=
        force_filter_gain_ * (reading.bucket_force.tangential_N - filtered_force_.tangential_N);
    filtered_force_.normal_N += force_filter_gain_ * (reading.bucket_force.normal_N - filtered_force_.normal_N);
  }
  measurement.theta_rad = observer_.theta_rad();
  measurement.theta_dot_rad_s = observer_.theta_dot_rad_s();
  measurement.bucket_force = filtered_force_;
}

ControlOutput RobustDigLaw::step(const DesiredTrajectory& plan, std::int64_t plan_sample, const TrajectorySample& rest,
                                 const JointMeasurement& measurement) {
  const TrajectorySample& desired = plan_sample < 0 ? rest : plan.at(static_cast<std::size_t>(plan_sample));
  const auto k = static_cast<double>(plan_sample);
  // θ̇d at t_k: the forward difference of the half sample before.
  const TrajectorySample rate_reference = plan_point(plan, rest, k - 0.5);
  const JointVector e = measurement.theta_rad - desired.theta_rad;
  const JointVector e_dot = measurement.theta_dot_rad_s - rate_reference.theta_dot_rad_s;
  rejected_disturbance_rad_s2_ +=
      disturbance_filter_gain_ * (observer_.disturbance_rad_s2() - rejected_disturbance_rad_s2_);
  const JointVector correction = -gains_.ke_1_s2 * e - gains_.kv_1_s * e_dot - gains_.ka * previous_correction_rad_s2_ -
                                 controller_.settings().robust.disturbance_rejection * rejected_disturbance_rad_s2_;
  // The feedforward where the sample's mean force must match the plan: poses and loads at
  // k + ½ + δ, the rates (forward differences) half a sample and the accelerations a whole
  // sample earlier than that. The correction is already formed: this point only sets Eq. (7).
  TrajectorySample feedforward = plan_point(plan, rest, k + feedforward_lead_);
  feedforward.theta_dot_rad_s = plan_point(plan, rest, k + feedforward_lead_ - 0.5).theta_dot_rad_s;
  feedforward.theta_ddot_rad_s2 = plan_point(plan, rest, k + feedforward_lead_ - 1.0).theta_ddot_rad_s2;
  ControlOutput out = controller_.target_with_correction(feedforward, measurement, correction);
  if (out.status != ControlStatus::ok) return out;  // zero command; the caller's fault reaction holds
  const model::CylinderForces target_N = out.command_N;
  out.saturated_cylinders = compensator_.command_for(target_N, controller_.force_limits(), out.command_N);
  previous_correction_rad_s2_ = correction;
  previous_accel_rad_s2_ = accel_rad_s2_;
  accel_rad_s2_ = feedforward.theta_ddot_rad_s2 + correction;
  return out;
}

}  // namespace excavator::control
