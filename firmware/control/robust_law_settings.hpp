#pragma once
/// Which control law the firmware runs, and the parameters of the second one (docs/CONTROL.md,
/// "The robust law"). Plain data; config/default.toml holds every value with its source.
///
/// - `paper`: the composite controller of Eqs. (7), (10)–(12) exactly as the paper gives it,
///   joint rates from a backward difference of two encoder readings.
/// - `robust`: the same computed-torque structure and the same plan, with
///   (1) joint rates, and the acceleration the model misses, from a per-joint extended-state
///       observer run on every 0.001 s reading (velocity_observer.hpp);
///   (2) the PD gains designed in discrete time for the loop with the zero-order hold and the
///       cylinders' first-order pressure lag in it (sampled_data_design.hpp);
///   (3) the known lag inverted on the force command (lag_compensator.hpp), so that each
///       cylinder's force reaches the law's value at the end of the sample;
///   (4) the bucket force sensor low-pass filtered before it enters the force term.
namespace excavator::control {

enum class ControlLaw { paper, robust };

struct RobustLawSettings {
  /// The controller's model of the cylinders' pressure lag T (F' = (u − F)/T); 0: none.
  double actuator_time_constant_s = 0.0;
  /// The closed-loop specification the sampled-data design maps to its dominant poles.
  double overshoot_fraction = 0.0;
  double settling_time_s = 0.0;
  /// Where the design puts the third (actuator) pole of the sampled loop, as a radius in z.
  double actuator_pole_z = 0.0;
  /// The observer's three poles, all at this bandwidth (z = exp(−bandwidth · 0.001 s)).
  double observer_bandwidth_rad_s = 0.0;
  /// Fraction of the observer's acceleration-disturbance estimate subtracted from the command
  /// (0: none; 1: all).
  double disturbance_rejection = 0.0;
  /// Time constant of the first-order filter, run once per sample, between the observer's
  /// disturbance estimate and the command (0: none). It keeps the rejection to the slow part
  /// (mass and soil errors): the fast part also holds the lag model's error, and cancelling
  /// that would close a second loop as fast as the observer.
  double disturbance_filter_time_constant_s = 0.0;
  /// Time constant of the first-order filter on the bucket force sensor (0: unfiltered).
  double force_filter_time_constant_s = 0.0;
};

}  // namespace excavator::control
