// The closed loop the gains are designed for, Eq. (13) with the nonlinear terms cancelled and no
// force error: ë + Kv·ė + Kp·e = 0 per joint, from an initial offset e(0) = e0, ė(0) = 0.
// First in continuous time (the design's assumption), then as the firmware really runs it: the
// PD law evaluated every 0.01 s sample and held in between (zero-order hold) on the double
// integrator ë = u that the computed torque leaves behind. The sampled loop overshoots more;
// the measured figures are recorded for docs/.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <utility>
#include <vector>

#include "firmware/control/gain_design.hpp"
#include "tests/model/record_measurement.hpp"

namespace excavator::control {
namespace {

using testing::record_measurement;

constexpr double kInitialOffset_rad = 0.01;
constexpr double kFineStep_s = 1e-5;  // ≈ 1/1500 of the 0.093 s damped period
constexpr double kHorizon_s = 0.5;    // five settling times
constexpr double kSamplePeriod_s = 0.01;
constexpr double kBand = 0.02;  // the 2 % settling band

PdGains paper_gains() {
  const GainDesign d = design_pd_gains({0.10, 0.1});
  EXPECT_EQ(d.status, GainDesignStatus::ok);
  return d.gains;
}

/// e(t) on the fine grid t = k·kFineStep_s.
using ErrorHistory = std::vector<double>;

ErrorHistory continuous_response(const PdGains& g) {
  // Classical RK4 of (e, ė)' = (ė, −Kp·e − Kv·ė).
  const auto accel = [&](double e, double e_dot) { return -g.kp_1_s2 * e - g.kv_1_s * e_dot; };
  double e = kInitialOffset_rad;
  double v = 0.0;
  const double h = kFineStep_s;
  ErrorHistory history{e};
  const auto steps = static_cast<int>(std::lround(kHorizon_s / h));
  for (int k = 0; k < steps; ++k) {
    const double k1e = v, k1v = accel(e, v);
    const double k2e = v + 0.5 * h * k1v, k2v = accel(e + 0.5 * h * k1e, v + 0.5 * h * k1v);
    const double k3e = v + 0.5 * h * k2v, k3v = accel(e + 0.5 * h * k2e, v + 0.5 * h * k2v);
    const double k4e = v + h * k3v, k4v = accel(e + h * k3e, v + h * k3v);
    e += h / 6.0 * (k1e + 2.0 * k2e + 2.0 * k3e + k4e);
    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    history.push_back(e);
  }
  return history;
}

ErrorHistory sampled_response(const PdGains& g) {
  // u is computed from the state at each sample and held; between samples ë = u is integrated
  // exactly: e(t_k + s) = e_k + ė_k·s + u_k·s²/2.
  const auto fine_per_sample = static_cast<int>(std::lround(kSamplePeriod_s / kFineStep_s));
  const auto samples = static_cast<int>(std::lround(kHorizon_s / kSamplePeriod_s));
  double e = kInitialOffset_rad;
  double v = 0.0;
  ErrorHistory history;
  for (int k = 0; k < samples; ++k) {
    const double u = -g.kp_1_s2 * e - g.kv_1_s * v;
    for (int i = 0; i < fine_per_sample; ++i) {
      const double s = static_cast<double>(i) * kFineStep_s;
      history.push_back(e + v * s + 0.5 * u * s * s);
    }
    e += v * kSamplePeriod_s + 0.5 * u * kSamplePeriod_s * kSamplePeriod_s;
    v += u * kSamplePeriod_s;
  }
  history.push_back(e);
  return history;
}

struct Transient {
  double overshoot_fraction = 0.0;  ///< largest excursion past zero, over e0
  double settling_time_s = 0.0;     ///< from then on |e| ≤ 2 % of e0
};

Transient measure(const ErrorHistory& e) {
  Transient t;
  double most_negative = 0.0;
  std::size_t last_outside = 0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    most_negative = std::min(most_negative, e[k]);
    if (std::abs(e[k]) > kBand * kInitialOffset_rad) last_outside = k;
  }
  t.overshoot_fraction = -most_negative / kInitialOffset_rad;
  t.settling_time_s = static_cast<double>(last_outside + 1) * kFineStep_s;
  return t;
}

/// The extremes of e after t = 0 (where ė changes sign), as (time, value).
std::vector<std::pair<double, double>> extremes(const ErrorHistory& e) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 1; k + 1 < e.size(); ++k) {
    const double before = e[k] - e[k - 1];
    const double after = e[k + 1] - e[k];
    if (before * after < 0.0) out.emplace_back(static_cast<double>(k) * kFineStep_s, e[k]);
  }
  return out;
}

TEST(ErrorDynamics, ContinuousLoopOvershootsTenPercent) {
  const Transient t = measure(continuous_response(paper_gains()));
  EXPECT_NEAR(t.overshoot_fraction, 0.10, 0.001);
  record_measurement("continuous_overshoot_percent", 100.0 * t.overshoot_fraction);
}

TEST(ErrorDynamics, ContinuousLoopIsInsideTheTwoPercentBandByTheSpecifiedTenthOfASecond) {
  // The strict 2 % band is entered at 87.6 ms, before the 0.1 s of the specification: the design
  // rule t_s = 4/(ζ·ωn) bounds the decay envelope, and the response itself crosses into the band
  // on the way back from its first undershoot (its next extreme is only 1 %).
  const Transient t = measure(continuous_response(paper_gains()));
  EXPECT_LE(t.settling_time_s, 0.1);
  EXPECT_NEAR(t.settling_time_s, 0.0876, 0.0005) << "closed-form last exit from the 2 % band";
  record_measurement("continuous_settling_time_2pct_s", t.settling_time_s);
}

TEST(ErrorDynamics, ContinuousLoopDecaysAtTheDesignRateOfFourOverTheSettlingTime) {
  // Successive extremes shrink as exp(−ζ·ωn·t): the measured rate σ must give the specified
  // settling time through the design's own rule, t_s = 4/σ = 0.1 s.
  const auto ext = extremes(continuous_response(paper_gains()));
  ASSERT_GE(ext.size(), 2U);
  EXPECT_LT(ext[0].second, 0.0);  // the first extreme is the undershoot
  EXPECT_NEAR(-ext[0].second / kInitialOffset_rad, 0.10, 0.001);
  const double sigma_1_s = std::log(std::abs(ext[0].second / ext[1].second)) / (ext[1].first - ext[0].first);
  EXPECT_NEAR(4.0 / sigma_1_s, 0.1, 0.002);
  record_measurement("continuous_envelope_settling_time_s", 4.0 / sigma_1_s);
}

TEST(ErrorDynamics, SampledLoopWithTheZeroOrderHoldOvershootsMoreThanTheDesign) {
  const PdGains g = paper_gains();
  const Transient continuous = measure(continuous_response(g));
  const Transient sampled = measure(sampled_response(g));
  EXPECT_GT(sampled.overshoot_fraction, 0.10) << "the 0.01 s hold adds phase lag: more overshoot than designed";
  EXPECT_GT(sampled.overshoot_fraction, continuous.overshoot_fraction + 0.01);
  // It still converges: ωn·T = 0.68 is well inside the sampled loop's stability region.
  EXPECT_LT(sampled.settling_time_s, 0.3);
  record_measurement("sampled_overshoot_percent", 100.0 * sampled.overshoot_fraction);
  record_measurement("sampled_settling_time_2pct_s", sampled.settling_time_s);
}

TEST(ErrorDynamics, SampledLoopPoleRadiusShowsItIsStableButLessDamped) {
  // The hold turns the loop into e_{k+1} = A·e_k with A = [1 T; 0 1] − [T²/2; T]·[Kp Kv];
  // its poles are the roots of z² − tr(A)·z + det(A).
  const PdGains g = paper_gains();
  const double t = kSamplePeriod_s;
  const double a11 = 1.0 - 0.5 * t * t * g.kp_1_s2, a12 = t - 0.5 * t * t * g.kv_1_s;
  const double a21 = -t * g.kp_1_s2, a22 = 1.0 - t * g.kv_1_s;
  const double det = a11 * a22 - a12 * a21;
  const double trace = a11 + a22;
  ASSERT_LT(trace * trace, 4.0 * det) << "complex pair expected";
  const double radius = std::sqrt(det);
  const double angle = std::acos(trace / (2.0 * radius));
  // The equivalent continuous damping of that pole pair, ζ = −ln r / √(ln² r + θ²).
  const double zeta_equivalent = -std::log(radius) / std::hypot(std::log(radius), angle);
  EXPECT_LT(radius, 1.0);
  EXPECT_LT(zeta_equivalent, g.damping_ratio);
  record_measurement("sampled_pole_radius", radius);
  record_measurement("sampled_equivalent_damping_ratio", zeta_equivalent);
}

}  // namespace
}  // namespace excavator::control
