#include "firmware/control/digging_controller.hpp"

#include <cmath>

#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/kinematics.hpp"

namespace excavator::control {

const char* to_string(ControlStatus status) {
  switch (status) {
    case ControlStatus::ok: return "ok";
    case ControlStatus::actuator_singular: return "actuator singular (Γ not invertible)";
    case ControlStatus::non_finite: return "non-finite command (NaN or infinite input)";
  }
  return "unknown";
}

namespace {

bool invertible(const model::CylinderState& c) {
  return c.assembled && (c.moment_arm_m.array().abs() >= kMinimumMomentArm_m).all();
}

}  // namespace

DiggingController::DiggingController(const model::ExcavatorParameters& nominal, const ControllerSettings& settings)
    : nominal_(nominal),
      settings_(settings),
      limits_(model::cylinder_force_limits(nominal.hydraulics)),
      geometry_trig_(model::geometry_trig(nominal)) {}

ControlOutput DiggingController::step(const TrajectorySample& desired, const JointMeasurement& measured) const {
  return evaluate(desired, measured, nullptr, true);
}

ControlOutput DiggingController::target_with_correction(const TrajectorySample& desired,
                                                        const JointMeasurement& measured,
                                                        const JointVector& correction_rad_s2) const {
  return evaluate(desired, measured, &correction_rad_s2, false);
}

ControlOutput DiggingController::evaluate(const TrajectorySample& desired, const JointMeasurement& measured,
                                          const JointVector* correction_rad_s2, bool saturate) const {
  ControlOutput out;
  const double payload_kg = desired.expected_payload_kg;
  // The sines and cosines of θd (3 sincos calls) and of θ (turned from θd's by the tracking
  // error, no call), shared by Γ, D, C, G, the Jacobian and the sensor's frame
  // (configuration_trig.hpp).
  const model::ConfigurationTrig trig_d = model::configuration_trig(desired.theta_rad, model::PairSines::computed);
  const model::LinkAngleTrig link = model::link_angle_trig_near(trig_d.link, measured.theta_rad);
  const model::ConfigurationTrig trig{link, model::link_pair_trig(link, model::PairSines::computed)};
  const model::CylinderState cyl_d =
      model::cylinder_state(nominal_.hydraulics, model::pin_angle_trig(geometry_trig_, trig_d));
  const model::CylinderState cyl =
      model::cylinder_state(nominal_.hydraulics, model::pin_angle_trig(geometry_trig_, trig));
  if (!invertible(cyl_d) || !invertible(cyl)) {
    out.status = ControlStatus::actuator_singular;
    return out;  // zero force command: the caller's safe reaction decides what to hold
  }

  // Primary controller, Eq. (7).
  const model::ChainCoefficients chain = model::chain_coefficients(nominal_, payload_kg);  // θd and θ alike
  const model::TipJacobian jacobian_d = model::tip_jacobian(nominal_, trig_d.link);
  const JointVector load_d = -(jacobian_d.transpose() * desired.expected_force_on_tip_N);
  // D·θ̈d and C·θ̇d as products through the chain's structure, without forming D or C.
  JointVector tau_ff = model::gravity_torque_Nm(chain, trig_d) +
                       model::friction_torque_Nm(nominal_, desired.theta_dot_rad_s) + load_d +
                       model::inertia_times(chain, trig_d, desired.theta_ddot_rad_s2);
  if (settings_.coriolis == model::CoriolisModel::full) {
    tau_ff += model::coriolis_torque_Nm(chain, trig_d, desired.theta_dot_rad_s);
  }
  // Γ is diagonal: Γ⁻¹ is one division per joint.
  const model::CylinderForces u_primary = tau_ff.cwiseQuotient(cyl_d.moment_arm_m);

  // Secondary PD position–force controller, Eq. (10). At θ only D and the Jacobian are needed.
  // The sensor's frame turns with θ234 = φ4.
  const PlaneVector force =
      model::sensor_to_tip_force(measured.bucket_force, model::bucket_cutting_direction(trig.link, geometry_trig_));
  const model::TipJacobian jacobian = model::tip_jacobian(nominal_, trig.link);
  const JointVector load = -(jacobian.transpose() * force);
  const JointVector e = measured.theta_rad - desired.theta_rad;
  const JointVector e_dot = measured.theta_dot_rad_s - desired.theta_dot_rad_s;
  const JointVector pd_accel =
      correction_rad_s2 != nullptr
          ? *correction_rad_s2
          : JointVector(-settings_.gains.kp_1_s2.cwiseProduct(e) - settings_.gains.kv_1_s.cwiseProduct(e_dot));
  const JointVector tau_secondary =
      -settings_.gains.kf.cwiseProduct(load - load_d) + model::inertia_times(chain, trig, pd_accel);
  const model::CylinderForces u_secondary = tau_secondary.cwiseQuotient(cyl.moment_arm_m);

  // Total input, Eq. (11), within what the cylinders can push or pull.
  out.command_N = u_primary + u_secondary;
  if (!out.command_N.allFinite()) {
    // A non-finite measurement (or model value) must never reach the cylinders: saturation
    // would let NaN through. Zero command and a status; the caller's fault reaction holds.
    out.status = ControlStatus::non_finite;
    out.command_N.setZero();
    return out;
  }
  if (saturate) out.saturated_cylinders = model::saturate_cylinder_forces(limits_, out.command_N);
  out.feedforward_torque_Nm = tau_ff;
  out.commanded_torque_Nm = cyl.moment_arm_m.cwiseProduct(out.command_N);
  out.expected_force_on_tip_N = desired.expected_force_on_tip_N;
  out.measured_force_on_tip_N = force;
  return out;
}

}  // namespace excavator::control
