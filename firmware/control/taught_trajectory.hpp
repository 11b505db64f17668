#pragma once
/// A taught plan: the controller's DesiredTrajectory from a dig an operator performed, as the
/// paper's conclusions propose before full autonomy (docs/TEACH_AND_REPEAT.md). excavator-teach
/// makes its samples from the teach run's bus log (the encoders' path, smoothed and
/// differentiated, and the measured bucket forces); this builder checks them and fills the same
/// table build_desired_trajectory() fills for the planned stroke, so the controller, the plant
/// and the reports use a taught plan exactly as a planned one.
///
/// Samples k = 0..N: sample k at time k·T (T the control period); the last one is the plan's
/// rest pose, as for the planned stroke: its rates and accelerations are set to zero (the plan
/// holds its end point). The tip and the bucket angle come from the nominal model's forward
/// kinematics (Eq. 1), so they are what the controller's model sees at θd.
///
/// Built once at initialisation into caller-provided storage (no heap); O(N).
#include <cstddef>
#include <span>

#include "firmware/control/desired_trajectory.hpp"
#include "firmware/model/excavator_parameters.hpp"

namespace excavator::control {

/// One sample of a taught plan, in SI units.
struct TaughtSample {
  double time_s = 0.0;
  JointVector theta_rad = JointVector::Zero();
  JointVector theta_dot_rad_s = JointVector::Zero();
  JointVector theta_ddot_rad_s2 = JointVector::Zero();
  PlaneVector expected_force_on_tip_N = PlaneVector::Zero();  ///< F^d in the base frame
  double expected_soil_volume_m3 = 0.0;
  double expected_payload_kg = 0.0;
};

enum class TaughtPlanStatus {
  ok,
  too_few_samples,       ///< fewer than two samples (a plan needs a sample and its rest pose)
  too_many_samples,      ///< more than kMaxTrajectorySamples
  wrong_period,          ///< the period given is not a positive finite number
  off_the_time_grid,     ///< sample k is not at k·T (within 1 µs)
  non_finite,            ///< a value is NaN or infinite
  negative_soil,         ///< a soil volume or payload below zero
  joint_limit_violated,  ///< θ of `failed_sample` leaves the nominal joint limits
};

[[nodiscard]] const char* to_string(TaughtPlanStatus status);

struct TaughtPlanBuild {
  TaughtPlanStatus status = TaughtPlanStatus::too_few_samples;
  std::size_t failed_sample = 0;  ///< index into the samples given
  int violated_joint = -1;        ///< 0, 1, 2 for θ2, θ3, θ4 (joint_limit_violated only)
};

/// Fills `out` with the taught plan `samples` at control period `period_s`, checked against the
/// nominal model's joint limits. On a failure `out` is left empty (samples() == 0).
[[nodiscard]] TaughtPlanBuild build_taught_trajectory(const model::ExcavatorParameters& nominal,
                                                      std::span<const TaughtSample> samples, double period_s,
                                                      DesiredTrajectory& out);

}  // namespace excavator::control
