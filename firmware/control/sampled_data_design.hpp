#pragma once
/// Gains of the robust law's secondary loop, designed in discrete time with the zero-order
/// hold and the cylinders' lag inside the loop (docs/CONTROL.md, "The robust law").
///
/// Per joint, with the computed torque cancelling the model, the tracking error obeys ë = a,
/// where the correction a reaches the joint through the lag inverse of lag_compensator.hpp:
/// over sample k it ramps from a_{k−1} to a_k along s(t) (first_order_lag.hpp). Exactly, with
/// S1 = ∫s, S2 = ∫(h − t)s:
///     e_{k+1}  = e_k + h·ė_k + (h²/2 − S2)·a_{k−1} + S2·a_k
///     ė_{k+1}  = ė_k + (h − S1)·a_{k−1} + S1·a_k
/// The law a_k = −k_e·e_k − k_v·ė_k − k_a·a_{k−1} places the three poles of this loop: the
/// dominant pair where the continuous specification (overshoot, settling time: ζ, ωn as in
/// gain_design.hpp) maps them, z = e^(s·h), and the third at `actuator_pole_z`. Without lag this
/// is the exact discrete equivalent of the paper's Eq. (13) design, which the paper's own
/// continuous gains miss through the hold (16 % overshoot instead of 10 %, docs/CONTROL.md).
///
/// design_sampled_gains(): O(1) (3×3 fixed-size algebra), no allocation; a specification
/// gain_design.hpp refuses, a non-positive period or a pole outside (−1, 1) give status
/// `invalid` and zero gains.
#include "firmware/control/first_order_lag.hpp"
#include "firmware/control/gain_design.hpp"

namespace excavator::control {

struct SampledGains {
  double ke_1_s2 = 0.0;  ///< on the position error, per s² (rad/s² per rad)
  double kv_1_s = 0.0;   ///< on the rate error
  double ka = 0.0;       ///< on the previous sample's correction (dimensionless)
};

enum class SampledDesignStatus { ok, invalid };

struct SampledDesign {
  SampledDesignStatus status = SampledDesignStatus::invalid;
  SampledGains gains;
  double pole_radius = 0.0;  ///< |z| of the dominant pair
};

[[nodiscard]] SampledDesign design_sampled_gains(const TransientSpec& spec, const HeldLag& lag, double actuator_pole_z);

}  // namespace excavator::control
