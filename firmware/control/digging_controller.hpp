#pragma once
/// The paper's composite controller, evaluated once per 0.01 s sample.
///
/// Primary controller, Eq. (7) — computed torque on the plan and the expected load:
///     τ_ff = D(θd)·θ̈d + C(θd, θ̇d)·θ̇d + G(θd) + β·θ̇d + F_load^d,   u^d = Γ(θd)⁻¹·τ_ff
/// Secondary PD position–force controller, Eq. (10):
///     û = Γ(θ)⁻¹·[D(θ)·(−Kp·e − Kv·ė) − Kf·ΔF_load],   e = θ − θd,  ΔF_load = F_load − F_load^d
/// Total input, Eq. (11): u = u^d + û, saturated at the cylinders' force limits.
///
/// F_load is the joint-space load of Eq. (2)'s τ = Γ·F − F_load, i.e. F_load = −Jᵀ·f for the
/// soil's force f on the tip: F^d from the plan's expected force at θd, F from the measured
/// force at θ. Substituting into Eq. (2) gives ë + Kv·ė + Kp·e + D⁻¹·(I + Kf)·ΔF_load = 0, so
/// Kf = −I removes the force error from the error dynamics entirely (the paper's Eq. (13) is
/// this with its Kf standing for I + Kf: Eq. (12) feeds the measured load forward). The
/// default configuration uses Kf = −I; docs/CONTROL.md shows the effect of other values.
///
/// step(): O(1), no allocation, no OS call; failures are statuses.
#include "firmware/control/desired_trajectory.hpp"
#include "firmware/control/robust_law_settings.hpp"
#include "firmware/model/dynamics.hpp"
#include "firmware/model/force_sensor_frame.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"

namespace excavator::control {

struct ControllerGains {
  JointVector kp_1_s2 = JointVector::Zero();
  JointVector kv_1_s = JointVector::Zero();
  JointVector kf = JointVector::Zero();  ///< diagonal of Kf (dimensionless)
};

struct ControllerSettings {
  ControllerGains gains;
  model::CoriolisModel coriolis = model::CoriolisModel::full;  ///< `neglected`: the reduced model
  ControlLaw law = ControlLaw::paper;                          ///< which law DigTask runs (robust_law_settings.hpp)
  RobustLawSettings robust;                                    ///< used when law == robust
};

/// What the controller knows of the machine at a sample.
struct JointMeasurement {
  JointVector theta_rad = JointVector::Zero();
  JointVector theta_dot_rad_s = JointVector::Zero();
  hal::io::SensorForce bucket_force;
};

enum class ControlStatus {
  ok,
  actuator_singular,  ///< Γ is not invertible at θd or θ (a cylinder has no moment arm there)
  non_finite,         ///< the command came out NaN or infinite (a non-finite input); zeroed
};

[[nodiscard]] const char* to_string(ControlStatus status);

struct ControlOutput {
  ControlStatus status = ControlStatus::ok;
  model::CylinderForces command_N = model::CylinderForces::Zero();  ///< u, after saturation
  JointVector feedforward_torque_Nm = JointVector::Zero();          ///< τ_ff, the bracket of Eq. (7)
  JointVector commanded_torque_Nm = JointVector::Zero();            ///< Γ(θ)·u as the controller expects it
  PlaneVector expected_force_on_tip_N = PlaneVector::Zero();        ///< f^d
  PlaneVector measured_force_on_tip_N = PlaneVector::Zero();        ///< f from the sensor
  int saturated_cylinders = 0;
};

class DiggingController {
 public:
  /// Keeps references: `nominal` must outlive the controller.
  DiggingController(const model::ExcavatorParameters& nominal, const ControllerSettings& settings);

  [[nodiscard]] ControlOutput step(const TrajectorySample& desired, const JointMeasurement& measured) const;

  /// The robust law's use of the same structure (robust_dig_law.hpp): Eq. (10)'s PD
  /// acceleration −Kp·e − Kv·ė replaced by `correction_rad_s2`, and `command_N` left
  /// unsaturated (the lag compensator saturates what it finally commands); commanded_torque_Nm
  /// is Γ(θ) times that target. Same statuses as step().
  [[nodiscard]] ControlOutput target_with_correction(const TrajectorySample& desired, const JointMeasurement& measured,
                                                     const JointVector& correction_rad_s2) const;

  [[nodiscard]] const ControllerSettings& settings() const { return settings_; }

  [[nodiscard]] const model::CylinderForceLimits& force_limits() const { return limits_; }

 private:
  /// Both laws' arithmetic: `correction_rad_s2` null means the paper's PD term; `saturate`.
  [[nodiscard]] ControlOutput evaluate(const TrajectorySample& desired, const JointMeasurement& measured,
                                       const JointVector* correction_rad_s2, bool saturate) const;

  const model::ExcavatorParameters& nominal_;
  ControllerSettings settings_;
  model::CylinderForceLimits limits_;
  model::GeometryTrig geometry_trig_;  ///< the nominal machine's constant angles, computed once
};

/// Smallest |Γ_ii| (m) the controller will invert; below it the actuator is treated as singular.
inline constexpr double kMinimumMomentArm_m = 1e-3;

}  // namespace excavator::control
