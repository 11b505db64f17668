#pragma once
/// The robust law's per-subinterval and per-sample work (robust_law_settings.hpp,
/// docs/CONTROL.md "The robust law"), driven by DigTask when ControllerSettings::law is robust.
///
/// Per reading (0.001 s): the extended-state observer advances by the subintervals since the
/// last reading with the acceleration the law asked for in them (ramped as the lag compensator
/// makes the force ramp) and corrects with the encoders; the bucket force is low-pass filtered.
/// Per sample (0.01 s): the sampled-data correction
///     a_k = −k_e·(θ̂ − θd) − k_v·(θ̂' − θ̇d) − k_a·a_{k−1} − ε·d̄,   d̄ = low-pass(d̂)
/// goes into the computed-torque structure of Eqs. (7), (10), (11) in place of the PD term,
/// and the force it asks for is commanded through the lag inverse.
///
/// Timing of the plan. The plan's rates are forward differences (Figure 4's plan, as in the
/// paper): θ̇d_k belongs to the middle of sample k, θ̈d_k to its end. The rate error is taken
/// against the plan's rate at t_k itself (the plan read half a sample back), and the
/// feedforward of Eq. (7) is evaluated where the sample's mean force must match the plan:
/// half a sample ahead for a zero-order hold, plus the lag inverse's ramp delay
/// δ = 1 − S1/h (0 without lag, → ½ for a long one). Without this the plan's half-sample
/// offsets become a steady tracking error of Kv·(h/2)·θ̈d / Kp, the larger part of the paper
/// law's own error (docs/CONTROL.md).
///
/// on_reading() and step(): O(1), no allocation, no OS call.
#include <cstdint>

#include "firmware/control/digging_controller.hpp"
#include "firmware/control/lag_compensator.hpp"
#include "firmware/control/sampled_data_design.hpp"
#include "firmware/control/velocity_observer.hpp"
#include "hal/io/sensor_reading.hpp"

namespace excavator::control {

class RobustDigLaw {
 public:
  /// Keeps a reference to `controller`, which must outlive the law. The gains come from its
  /// settings().robust (a specification the design refuses leaves them zero; the
  /// configuration loader refuses such a file first).
  RobustDigLaw(const DiggingController& controller, int subintervals_per_sample, double subinterval_s);

  /// A reading `subintervals` (≥ 1) after the previous one (0: the first reading), taken at
  /// the end of subinterval `subinterval_in_sample` (0-based) of the sample in force. Fills
  /// `measurement` with the estimates the next step() uses.
  void on_reading(const hal::io::SensorReading& reading, int subintervals, int subinterval_in_sample,
                  JointMeasurement& measurement);

  /// The command for plan sample `plan_sample` of `plan` (negative: the hold before it, at
  /// `rest`) from the estimates in `measurement`.
  [[nodiscard]] ControlOutput step(const DesiredTrajectory& plan, std::int64_t plan_sample,
                                   const TrajectorySample& rest, const JointMeasurement& measurement);

  [[nodiscard]] const SampledGains& gains() const { return gains_; }
  [[nodiscard]] const VelocityObserver& observer() const { return observer_; }

 private:
  const DiggingController& controller_;
  HeldLag lag_;
  double subinterval_s_;
  SampledGains gains_;
  VelocityObserver observer_;
  LagCompensator compensator_;
  double feedforward_lead_ = 0.0;         ///< ½ + δ, in samples
  double force_filter_gain_ = 1.0;        ///< 1 − e^(−h/τ) per reading; 1: unfiltered
  double disturbance_filter_gain_ = 1.0;  ///< 1 − e^(−h/τ) per sample; 1: unfiltered
  model::JointVector rejected_disturbance_rad_s2_ = model::JointVector::Zero();
  hal::io::SensorForce filtered_force_;
  model::JointVector previous_accel_rad_s2_ = model::JointVector::Zero();       ///< A_{k−1}: plan + correction
  model::JointVector accel_rad_s2_ = model::JointVector::Zero();                ///< A_k
  model::JointVector previous_correction_rad_s2_ = model::JointVector::Zero();  ///< a_{k−1}
};

}  // namespace excavator::control
