#include "firmware/control/first_order_lag.hpp"

#include <cmath>

namespace excavator::control {
namespace {

// Below this T/h the lag is numerically a zero-order hold (β < e^-1000).
constexpr double kNoLagRatio = 1e-3;

bool lags(const HeldLag& lag) {
  return lag.sample_period_s > 0.0 && lag.time_constant_s > kNoLagRatio * lag.sample_period_s;
}

}  // namespace

double lag_decay_per_sample(const HeldLag& lag) {
  return lags(lag) ? std::exp(-lag.sample_period_s / lag.time_constant_s) : 0.0;
}

double ramp_first_integral_s(const HeldLag& lag) {
  const double h = lag.sample_period_s;
  if (!lags(lag)) return h;
  const double t = lag.time_constant_s;
  const double beta = lag_decay_per_sample(lag);
  return (h - t * (1.0 - beta)) / (1.0 - beta);
}

double ramp_second_integral_s2(const HeldLag& lag) {
  const double h = lag.sample_period_s;
  if (!lags(lag)) return 0.5 * h * h;
  const double t = lag.time_constant_s;
  const double beta = lag_decay_per_sample(lag);
  return (0.5 * h * h - t * h + t * t * (1.0 - beta)) / (1.0 - beta);
}

double ramp_fraction(const HeldLag& lag, double t0_s, double t1_s) {
  if (!lags(lag) || !(t1_s > t0_s)) return 1.0;
  const double t = lag.time_constant_s;
  const double beta = lag_decay_per_sample(lag);
  // ∫ (1 − e^(−τ/T)) dτ from t0 to t1, over (t1 − t0)(1 − β).
  const double integral = (t1_s - t0_s) - t * (std::exp(-t0_s / t) - std::exp(-t1_s / t));
  return integral / ((t1_s - t0_s) * (1.0 - beta));
}

}  // namespace excavator::control
