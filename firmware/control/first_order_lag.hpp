#pragma once
/// The cylinders' first-order pressure lag F' = (u − F)/T seen through the controller's
/// zero-order hold: the command u_k is held over one sample of length h, so the force obeys
///     F(t_k + t) = u_k + (F_k − u_k)·e^(−t/T),   F_{k+1} = β·F_k + (1 − β)·u_k,   β = e^(−h/T).
/// The robust law chooses u_k so that F_{k+1} equals the law's value w_k (lag_compensator.hpp);
/// then, inside the sample, F moves from w_{k−1} to w_k along the ramp
///     s(t) = (1 − e^(−t/T)) / (1 − β),   s(0) = 0, s(h) = 1,
/// and the integrals of s over the sample are what the sampled-data design and the observer
/// need. T = 0 (no lag) gives β = 0 and s ≡ 1: the plain zero-order hold.
///
/// All functions: O(1), no allocation; T < 0 or h ≤ 0 is the caller's error (treated as T = 0
/// or returns 1 for the fraction).
namespace excavator::control {

struct HeldLag {
  double sample_period_s = 0.0;  ///< h
  double time_constant_s = 0.0;  ///< T; 0: none
};

/// β = e^(−h/T), the part of the force at the start of a sample left at its end (0 without lag).
[[nodiscard]] double lag_decay_per_sample(const HeldLag& lag);

/// ∫₀ʰ s(t) dt: the velocity one unit step of the ramped acceleration adds over a sample.
[[nodiscard]] double ramp_first_integral_s(const HeldLag& lag);

/// ∫₀ʰ (h − t)·s(t) dt: the displacement it adds.
[[nodiscard]] double ramp_second_integral_s2(const HeldLag& lag);

/// The mean of s(t) over the subinterval [t0, t1] of a sample (0 ≤ t0 < t1 ≤ h).
[[nodiscard]] double ramp_fraction(const HeldLag& lag, double t0_s, double t1_s);

}  // namespace excavator::control
