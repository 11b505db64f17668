#include "firmware/control/taught_trajectory.hpp"

#include <cmath>

#include "firmware/model/kinematics.hpp"

namespace excavator::control {

const char* to_string(TaughtPlanStatus status) {
  switch (status) {
    case TaughtPlanStatus::ok: return "ok";
    case TaughtPlanStatus::too_few_samples: return "a taught plan needs at least two samples";
    case TaughtPlanStatus::too_many_samples: return "the taught plan has more samples than the firmware table holds";
    case TaughtPlanStatus::wrong_period: return "the control period is not a positive finite number";
    case TaughtPlanStatus::off_the_time_grid: return "the sample is not at its time k * sample_period_s";
    case TaughtPlanStatus::non_finite: return "a value is not a finite number";
    case TaughtPlanStatus::negative_soil: return "a soil volume or payload is negative";
    case TaughtPlanStatus::joint_limit_violated: return "a pose leaves the joint limits";
  }
  return "unknown";
}

namespace {

// The times are written with microsecond resolution; a sample further than that from its
// grid point was not taken at the control period.
constexpr double kTimeTolerance_s = 1e-6;

bool finite(const TaughtSample& s) {
  return std::isfinite(s.time_s) && s.theta_rad.allFinite() && s.theta_dot_rad_s.allFinite() &&
         s.theta_ddot_rad_s2.allFinite() && s.expected_force_on_tip_N.allFinite() &&
         std::isfinite(s.expected_soil_volume_m3) && std::isfinite(s.expected_payload_kg);
}

}  // namespace

struct TaughtTrajectoryBuilder {
  static TaughtPlanBuild build(const model::ExcavatorParameters& nominal, std::span<const TaughtSample> samples,
                               double period_s, DesiredTrajectory& out) {
    TaughtPlanBuild result;
    out.count_ = 0;
    if (!(period_s > 0.0) || !std::isfinite(period_s)) {
      result.status = TaughtPlanStatus::wrong_period;
      return result;
    }
    if (samples.size() < 2) return result;
    if (samples.size() > kMaxTrajectorySamples) {
      result.status = TaughtPlanStatus::too_many_samples;
      result.failed_sample = kMaxTrajectorySamples;
      return result;
    }
    const model::JointLimits& box = nominal.joint_limits;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const TaughtSample& in = samples[k];
      result.failed_sample = k;
      if (!finite(in)) {
        result.status = TaughtPlanStatus::non_finite;
        return result;
      }
      if (std::abs(in.time_s - static_cast<double>(k) * period_s) > kTimeTolerance_s) {
        result.status = TaughtPlanStatus::off_the_time_grid;
        return result;
      }
      if (in.expected_soil_volume_m3 < 0.0 || in.expected_payload_kg < 0.0) {
        result.status = TaughtPlanStatus::negative_soil;
        return result;
      }
      for (int i = 0; i < 3; ++i) {
        if (!(in.theta_rad(i) >= box.lower_rad(i) && in.theta_rad(i) <= box.upper_rad(i))) {
          result.status = TaughtPlanStatus::joint_limit_violated;
          result.violated_joint = i;
          return result;
        }
      }
      TrajectorySample& s = out.table_[k];
      s.time_s = static_cast<double>(k) * period_s;
      s.theta_rad = in.theta_rad;
      s.theta_dot_rad_s = in.theta_dot_rad_s;
      s.theta_ddot_rad_s2 = in.theta_ddot_rad_s2;
      s.tip_m = model::tip_position_m(nominal, in.theta_rad);
      s.bucket_angle_rad = model::bucket_angle_rad(in.theta_rad);
      s.expected_force_on_tip_N = in.expected_force_on_tip_N;
      s.expected_soil_volume_m3 = in.expected_soil_volume_m3;
      s.expected_payload_kg = in.expected_payload_kg;
    }
    // The rest pose: the end point with no motion, as the planned stroke ends.
    TrajectorySample& rest = out.table_[samples.size() - 1];
    rest.theta_dot_rad_s.setZero();
    rest.theta_ddot_rad_s2.setZero();
    out.count_ = samples.size();
    out.period_s_ = period_s;
    result.status = TaughtPlanStatus::ok;
    result.failed_sample = 0;
    return result;
  }
};

TaughtPlanBuild build_taught_trajectory(const model::ExcavatorParameters& nominal,
                                        std::span<const TaughtSample> samples, double period_s,
                                        DesiredTrajectory& out) {
  return TaughtTrajectoryBuilder::build(nominal, samples, period_s, out);
}

}  // namespace excavator::control
