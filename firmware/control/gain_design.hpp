#pragma once
/// PD gains of the secondary controller from a transient specification.
///
/// With the nonlinear terms cancelled, each joint's error obeys ë + Kv·ė + Kp·e = 0 (Eq. (13)),
/// a second-order system with Kp = ωn² and Kv = 2·ζ·ωn. The peak overshoot fixes the damping,
/// ζ = −ln(OS)/√(π² + ln²(OS)), and the textbook 2 % settling rule t_s ≈ 4/(ζ·ωn) fixes ωn.
/// (The rule's "4" rounds −ln(0.02) = 3.91; it is the convention behind the paper's numbers:
/// 10 % and 0.1 s give ζ = 0.5912, ωn = 67.66 rad/s.) O(1), no allocation.
namespace excavator::control {

struct TransientSpec {
  double overshoot_fraction = 0.0;  ///< 0.10 for 10 %; must lie in (0, 1)
  double settling_time_s = 0.0;     ///< 2 % band; must be > 0
};

enum class GainDesignStatus { ok, overshoot_out_of_range, settling_time_not_positive };

[[nodiscard]] const char* to_string(GainDesignStatus status);

struct PdGains {
  double damping_ratio = 0.0;
  double natural_frequency_rad_s = 0.0;
  double kp_1_s2 = 0.0;  ///< ωn²
  double kv_1_s = 0.0;   ///< 2·ζ·ωn
};

struct GainDesign {
  GainDesignStatus status = GainDesignStatus::overshoot_out_of_range;
  PdGains gains;
};

[[nodiscard]] GainDesign design_pd_gains(const TransientSpec& spec);

}  // namespace excavator::control
