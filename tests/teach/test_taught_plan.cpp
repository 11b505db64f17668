// The taught plan (tools/teleop/taught_plan.hpp): the smoothing fit gives back θ̇ and θ̈ of a
// known path within the bounds derived in the header, exactly what the window's moments predict
// on a cubic, and the plan comes from a bus log's frames as the codec encodes them.
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

#include "firmware/config/config_file.hpp"
#include "firmware/control/taught_trajectory.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "tools/teleop/taught_plan.hpp"

namespace excavator::teleop {
namespace {

constexpr double kReadingPeriod_s = 0.001;
constexpr double kQuantum_rad = 1e-5;  // the encoders' DBC resolution
constexpr double kHalfWindow_s = 0.02;

struct SinePath {
  model::JointVector offset_rad{0.3, -1.2, -1.0};
  model::JointVector amplitude_rad{0.2, 0.3, 0.5};
  model::JointVector omega_rad_s{1.5, 2.0, 3.0};
  [[nodiscard]] double theta(int j, double t) const {
    return offset_rad(j) + amplitude_rad(j) * std::sin(omega_rad_s(j) * t);
  }
  [[nodiscard]] double rate(int j, double t) const {
    return amplitude_rad(j) * omega_rad_s(j) * std::cos(omega_rad_s(j) * t);
  }
  [[nodiscard]] double acceleration(int j, double t) const {
    return -amplitude_rad(j) * omega_rad_s(j) * omega_rad_s(j) * std::sin(omega_rad_s(j) * t);
  }
};

std::vector<EncoderSample> sampled(const SinePath& path, bool quantised) {
  std::vector<EncoderSample> out;
  for (int i = -500; i <= 2500; ++i) {
    EncoderSample e;
    e.time_s = i * kReadingPeriod_s;
    for (int j = 0; j < 3; ++j) {
      const double v = path.theta(j, e.time_s);
      e.theta_rad(j) = quantised ? std::round(v / kQuantum_rad) * kQuantum_rad : v;
    }
    out.push_back(e);
  }
  return out;
}

// The header's bounds: bias |θ'''|·h²/10 on θ̇ and |θ''''|·h²/14 on θ̈ (continuous moments; the
// 41 discrete readings' moments are up to 5 % larger, hence the factor 1.1), and the
// quantisation's worst case 3q/(4h) on θ̇ and 5q/(√3·h²) on θ̈ (the half-quantum error of every
// reading, all of one sign where the fit's weights are).
TEST(TaughtPlanSmoothing, RatesAndAccelerationsOfAKnownPathAreWithinTheDerivedBounds) {
  const SinePath path;
  for (const bool quantised : {false, true}) {
    const std::vector<EncoderSample> readings = sampled(path, quantised);
    for (int k = 0; k <= 200; ++k) {
      const double t = k * 0.01;
      model::JointVector theta, rate, accel;
      ASSERT_TRUE(fit_quadratic(readings, t, kHalfWindow_s, theta, rate, accel));
      for (int j = 0; j < 3; ++j) {
        const double a = path.amplitude_rad(j);
        const double w = path.omega_rad_s(j);
        const double h2 = kHalfWindow_s * kHalfWindow_s;
        const double rate_bound =
            1.1 * a * w * w * w * h2 / 10.0 + (quantised ? 3.0 * kQuantum_rad / (4.0 * kHalfWindow_s) : 0.0);
        const double accel_bound =
            1.1 * a * w * w * w * w * h2 / 14.0 + (quantised ? 5.0 * kQuantum_rad / (std::sqrt(3.0) * h2) : 0.0);
        EXPECT_NEAR(rate(j), path.rate(j, t), rate_bound) << "joint " << j << " at " << t << " s";
        EXPECT_NEAR(accel(j), path.acceleration(j, t), accel_bound) << "joint " << j << " at " << t << " s";
        EXPECT_NEAR(theta(j), path.theta(j, t), 1e-5) << "joint " << j << " at " << t << " s";
      }
    }
  }
}

// On a cubic θ = c0 + c1·t + c2·t² + c3·t³ the fit over readings at kΔ, k = −20..20, is exact
// for θ and θ̈, and θ̇ carries c3·Δ²·Σk⁴/Σk² = c3·Δ²·1445332/5740 (Σk² = 2·20·21·41/6 = 5740,
// Σk⁴ = 2·20·21·41·1259/30 = 1445332): by hand, not by the code under test.
TEST(TaughtPlanSmoothing, OnACubicTheRateBiasIsTheWindowsMomentRatio) {
  const double c0 = 0.3, c1 = -0.2, c2 = 0.15, c3 = -0.4;
  std::vector<EncoderSample> readings;
  for (int i = -100; i <= 600; ++i) {
    const double t = i * kReadingPeriod_s;
    readings.push_back({t, model::JointVector::Constant(c0 + t * (c1 + t * (c2 + t * c3)))});
  }
  const double bias = c3 * kReadingPeriod_s * kReadingPeriod_s * 1445332.0 / 5740.0;
  for (const double t : {0.0, 0.1, 0.25, 0.5}) {
    model::JointVector theta, rate, accel;
    ASSERT_TRUE(fit_quadratic(readings, t, kHalfWindow_s, theta, rate, accel));
    EXPECT_NEAR(theta(0), c0 + t * (c1 + t * (c2 + t * c3)), 1e-12);
    EXPECT_NEAR(rate(0), c1 + t * (2 * c2 + 3 * c3 * t) + bias, 1e-10);
    EXPECT_NEAR(accel(0), 2 * c2 + 6 * c3 * t, 1e-8);
  }
}

TEST(TaughtPlanSmoothing, TooFewReadingsAreRefused) {
  std::vector<EncoderSample> readings{{0.0, model::JointVector::Zero()}, {0.001, model::JointVector::Zero()}};
  model::JointVector theta, rate, accel;
  EXPECT_FALSE(fit_quadratic(readings, 0.0, kHalfWindow_s, theta, rate, accel));
}

// A bus log as the plant and a controller write it: every 1-ms sensor set, and the status
// frames that open and close the dig, packed by the generated codec.
std::string teach_log(const SinePath& path) {
  std::ostringstream log;
  std::uint8_t counter = 0;
  const auto line = [&log](double t, const hal::protocol::PackedFrame& f) {
    char stamp[40];
    std::snprintf(stamp, sizeof stamp, "(%d.%06d) vcan0 %03X#", 1700000000 + static_cast<int>(t),
                  static_cast<int>(std::llround((t - std::floor(t)) * 1e6)), f.id);
    log << stamp;
    for (std::size_t i = 0; i < f.dlc; ++i) {
      char hex[3];
      std::snprintf(hex, sizeof hex, "%02X", f.data[i]);
      log << hex;
    }
    log << '\n';
  };
  const auto status = [&](double t, hal::protocol::ControllerState state) {
    hal::protocol::ControllerStatus s{};
    s.controller_state = state;
    line(t, hal::protocol::pack(s, 0));
  };
  for (int i = 0; i <= 1500; ++i) {
    const double t = i * kReadingPeriod_s;
    if (i == 200) status(t, hal::protocol::ControllerState::dig);
    if (i == 1200) status(t, hal::protocol::ControllerState::finished);
    hal::protocol::EncoderBoomArm ba{};
    ba.theta2_rad = path.theta(0, t);
    ba.theta3_rad = path.theta(1, t);
    hal::protocol::EncoderBucket b{};
    b.theta4_rad = path.theta(2, t);
    hal::protocol::BucketForce force{};
    force.force_tangential_N = i % 2 == 0 ? 1000.0 : 3000.0;  // mean 2000 N over any 10 ms
    force.force_normal_N = 0.0;
    line(t, hal::protocol::pack(ba, counter));
    line(t, hal::protocol::pack(b, counter));
    hal::protocol::PackedFrame f = hal::protocol::pack(force, counter);
    if (i == 100) f.data[0] ^= 0xFFU;  // a CRC failure (before the dig): refused and counted
    line(t, f);
    counter = hal::protocol::e2e_next_counter(counter);
  }
  return log.str();
}

TEST(TaughtPlanFromALog, ThePlanIsTheEncodersPathBetweenDigAndFinished) {
  const config::DigConfiguration cfg = config::load_dig_configuration(std::nullopt);
  const SinePath path;
  std::istringstream in(teach_log(path));
  trace::TraceReader reader(in, "teach.log");
  const TeachRecording rec = read_teach_recording(reader, cfg.nominal);
  EXPECT_EQ(rec.encoders.size(), 1501U);
  EXPECT_EQ(rec.forces.size(), 1500U);
  EXPECT_EQ(rec.unusable_frames, 1U);
  EXPECT_NEAR(rec.dig_end_s - rec.dig_start_s, 1.0, 1e-6);

  const std::vector<control::TaughtSample> samples = taught_samples(rec, cfg, config::Scenario::free, TeachSettings{});
  ASSERT_EQ(samples.size(), 101U);  // 0..1 s every 0.01 s
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t_log = 0.2 + static_cast<double>(k) * 0.01;  // the dig began 0.2 s into the log
    EXPECT_NEAR(samples[k].time_s, static_cast<double>(k) * 0.01, 1e-12);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(samples[k].theta_rad(j), path.theta(j, t_log), 1e-5) << "sample " << k;
      if (k + 1 < samples.size()) {
        EXPECT_NEAR(samples[k].theta_dot_rad_s(j), path.rate(j, t_log), 2e-3) << "sample " << k;
      }
    }
    // The mean of the sensor's readings, F_t = 1000 and 3000 N by turns along the resistance
    // axis: 2000 N in the base frame, whatever the bucket angle, less what the axis turns within
    // the 10-ms box: |θ̇234| ≤ Σ A·ω = 2.4 rad/s, 0.024 rad, 2000·(1 − cos 0.024) = 0.58 N.
    EXPECT_NEAR(samples[k].expected_force_on_tip_N.norm(), 2000.0, 0.6) << "sample " << k;
  }
  EXPECT_EQ(samples.back().theta_dot_rad_s, model::JointVector::Zero()) << "the rest pose";
  control::DesiredTrajectory plan;
  EXPECT_EQ(control::build_taught_trajectory(cfg.nominal, samples, 0.01, plan).status, control::TaughtPlanStatus::ok);
  EXPECT_EQ(plan.samples(), 100U);
}

TEST(TaughtPlanFromALog, ALogWithoutADigIsRefused) {
  const config::DigConfiguration cfg = config::load_dig_configuration(std::nullopt);
  std::istringstream in("(1700000000.000000) vcan0 181#0000000000\n");
  trace::TraceReader reader(in, "empty.log");
  const TeachRecording rec = read_teach_recording(reader, cfg.nominal);
  EXPECT_EQ(rec.unusable_frames, 1U) << "a frame of the wrong length";
  EXPECT_THROW((void)taught_samples(rec, cfg, config::Scenario::free, TeachSettings{}), TeachLogError);
}

}  // namespace
}  // namespace excavator::teleop
