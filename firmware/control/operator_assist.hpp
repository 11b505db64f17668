#pragma once
/// The operator assist of an electro-hydraulic excavator, what excavator-teleop runs in place
/// of the automatic dig (docs/TEACH_AND_REPEAT.md). The paper's conclusions propose that the
/// machine first repeat a dig an operator performed; this is how the operator performs it.
///
/// Each joystick deflection d_i ∈ [−1, 1] is a joint-rate demand θ̇r_i = d_i · max_rate_i, and
/// the joint reference θr integrates it sample by sample from the pose the machine stood at
/// when the assist started (start_at), kept inside the nominal model's joint limits. The joint
/// torque is a PD on that reference on the nominal model's inertia plus its gravity torque,
///     τ = G(θ) + D(θ)·(Kp·(θr − θ) + Kv·(θ̇r − θ̇)),   Kp = ωn², Kv = 2ζωn,
/// and the cylinder forces are u = Γ(θ)⁻¹·τ, saturated to what the cylinders can push or pull,
/// as the controller maps its torques (hydraulic_cylinders.hpp). The assist knows nothing of the
/// soil and carries no payload in its model: the soil pushes the machine off its reference, and
/// what is taught is what the encoders measured.
///
/// Joint rates are the backward difference of the last two distinct encoder readings, as the
/// DigTask measures them (dig_task.hpp), so a repeated reading keeps the last rate.
///
/// observe() and step(): O(1), no allocation, no OS call; fixed-size Eigen types only.
#include <cstdint>

#include "firmware/control/digging_controller.hpp"
#include "firmware/model/excavator_parameters.hpp"
#include "hal/io/sensor_reading.hpp"

namespace excavator::control {

struct OperatorAssistSettings {
  JointVector max_rate_rad_s = JointVector::Zero();  ///< rate at full deflection, > 0 per joint
  double natural_frequency_rad_s = 0.0;              ///< ωn of the PD, > 0
  double damping_ratio = 0.0;                        ///< ζ of the PD, > 0
  double sample_period_s = 0.0;                      ///< the period step() is called at, > 0
  double subinterval_s = 0.0;                        ///< the encoders' period, > 0
};

struct OperatorAssistOutput {
  ControlStatus status = ControlStatus::ok;
  model::CylinderForces command_N = model::CylinderForces::Zero();  ///< u, after saturation
  JointVector reference_rad = JointVector::Zero();                  ///< θr after this sample
  JointVector reference_rate_rad_s = JointVector::Zero();           ///< θ̇r (zero where a limit stops it)
  JointVector torque_Nm = JointVector::Zero();                      ///< τ before saturation
  int saturated_cylinders = 0;
};

class OperatorAssist {
 public:
  /// Keeps a reference: `nominal` must outlive the assist. The settings are taken as they are
  /// (the configuration loader checks them).
  OperatorAssist(const model::ExcavatorParameters& nominal, const OperatorAssistSettings& settings);

  /// Starts the reference at `theta_rad` (the machine's pose), at rest. Call before step().
  void start_at(const JointVector& theta_rad);

  /// Feeds the encoder reading of subinterval `tick` (its source_tick when ≥ 0): updates the
  /// measured pose and rates. A reading not newer than the last one changes nothing.
  void observe(const hal::io::SensorReading& reading, std::int64_t tick);

  /// One control sample with the operator's deflections (clamped to [−1, 1]): advances the
  /// reference and returns the cylinder forces. Failure modes, as statuses with a zero command:
  /// a non-finite deflection or measurement → non_finite; a pose where a cylinder has no moment
  /// arm → actuator_singular. The reference does not move on a failed sample.
  [[nodiscard]] OperatorAssistOutput step(const JointVector& deflection);

  [[nodiscard]] const JointVector& reference_rad() const { return reference_rad_; }
  /// The measurement the last step used.
  [[nodiscard]] const JointMeasurement& measurement() const { return measurement_; }

 private:
  const model::ExcavatorParameters& nominal_;
  OperatorAssistSettings settings_;
  model::CylinderForceLimits limits_;
  double kp_1_s2_;
  double kv_1_s_;
  JointVector reference_rad_ = JointVector::Zero();
  JointMeasurement measurement_;
  bool have_previous_ = false;
  std::int64_t previous_source_tick_ = 0;
};

}  // namespace excavator::control
