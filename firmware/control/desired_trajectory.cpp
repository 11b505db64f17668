#include "firmware/control/desired_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firmware/model/force_sensor_frame.hpp"

namespace excavator::control {

const char* to_string(TrajectoryStatus status) {
  switch (status) {
    case TrajectoryStatus::ok: return "ok";
    case TrajectoryStatus::invalid_spec: return "invalid trajectory specification";
    case TrajectoryStatus::too_many_samples: return "trajectory has more samples than the firmware table holds";
    case TrajectoryStatus::unreachable_target: return "a path point is out of the excavator's reach";
    case TrajectoryStatus::joint_limit_violated: return "a path point needs a joint beyond its limit";
  }
  return "unknown";
}

double minimum_jerk_progress(double t_s, double duration_s) {
  const double tau = std::clamp(t_s / duration_s, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

PathPoint digging_path_point(const DiggingPathSpec& spec, double u) {
  const int p = spec.depth_profile_exponent;
  const double w = 2.0 * u - 1.0;
  const double w_pow = std::pow(w, p);                     // p even: ≥ 0
  const double w_pow_rate = p * std::pow(w, p - 1) * 2.0;  // d(w^p)/du
  const PlaneVector chord = spec.end_m - spec.start_m;
  PathPoint point;
  point.position_m = spec.start_m + u * chord - PlaneVector(0.0, spec.depth_m * (1.0 - w_pow));
  point.tangent_m = chord + PlaneVector(0.0, spec.depth_m * w_pow_rate);
  return point;
}

namespace {

bool spec_is_valid(const DiggingPathSpec& spec, double period_s) {
  return std::isfinite(spec.start_m.x()) && std::isfinite(spec.start_m.y()) && std::isfinite(spec.end_m.x()) &&
         std::isfinite(spec.end_m.y()) && std::isfinite(spec.depth_m) && spec.depth_m >= 0.0 && spec.duration_s > 0.0 &&
         std::isfinite(spec.duration_s) && period_s > 0.0 && std::isfinite(period_s) &&
         spec.depth_profile_exponent >= 2 && spec.depth_profile_exponent % 2 == 0 &&
         (spec.end_m - spec.start_m).norm() > 0.0;
}

// Angle of `v` brought within π of `previous`, so the bucket angle never jumps by 2π.
double unwrapped_angle(const PlaneVector& v, double previous) {
  double a = std::atan2(v.y(), v.x());
  while (a - previous > std::numbers::pi) a -= 2.0 * std::numbers::pi;
  while (a - previous < -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

}  // namespace

struct TrajectoryBuilder {
  static TrajectoryBuild build(const model::ExcavatorParameters& nominal, const DiggingPathSpec& spec,
                               const model::SoilProfile& expected_soil, double period_s, DesiredTrajectory& out) {
    TrajectoryBuild result;
    out.count_ = 0;
    if (!spec_is_valid(spec, period_s)) return result;
    const double steps = std::round(spec.duration_s / period_s);
    if (!(steps >= 1.0) || steps > static_cast<double>(kMaxTrajectorySamples - 3)) {
      result.status = TrajectoryStatus::too_many_samples;
      return result;
    }
    const auto n = static_cast<std::size_t>(steps);
    // Poses for k = 0..N+2: the forward differences at k = N need k+1 and k+2 (the rest pose).
    const std::size_t poses = n + 3;
    // The tangent angle is kept continuous along the path (no 2π jumps); inverse kinematics
    // wraps the resulting joint angles, so the branch it starts on does not matter.
    const PlaneVector first_tangent = digging_path_point(spec, 0.0).tangent_m;
    double previous_angle = std::atan2(first_tangent.y(), first_tangent.x());
    for (std::size_t k = 0; k < poses; ++k) {
      TrajectorySample& s = out.table_[k];
      s.time_s = static_cast<double>(k) * period_s;
      const PathPoint point = digging_path_point(spec, minimum_jerk_progress(s.time_s, spec.duration_s));
      const double tangent_angle = unwrapped_angle(point.tangent_m, previous_angle);
      previous_angle = tangent_angle;
      s.tip_m = point.position_m;
      s.bucket_angle_rad = tangent_angle + nominal.bucket_attack_offset_rad;
      const model::IkResult ik = model::inverse_kinematics(nominal, s.tip_m, s.bucket_angle_rad);
      if (ik.status != model::IkStatus::ok) {
        result.status = ik.status == model::IkStatus::unreachable ? TrajectoryStatus::unreachable_target
                                                                  : TrajectoryStatus::joint_limit_violated;
        result.failed_sample = k;
        result.violated_joint = ik.violated_joint;
        return result;
      }
      s.theta_rad = ik.theta_rad;
    }
    // First-order forward differences, as the paper does: θ̇(k) = (θ(k+1) − θ(k))/T, θ̈ likewise.
    for (std::size_t k = 0; k + 1 < poses; ++k) {
      out.table_[k].theta_dot_rad_s = (out.table_[k + 1].theta_rad - out.table_[k].theta_rad) / period_s;
    }
    for (std::size_t k = 0; k + 2 < poses; ++k) {
      out.table_[k].theta_ddot_rad_s2 = (out.table_[k + 1].theta_dot_rad_s - out.table_[k].theta_dot_rad_s) / period_s;
    }
    // The expected soil reaction along the plan, the bucket cutting along the path tangent.
    const model::BucketCapacity bucket{nominal.bucket_width_m, nominal.bucket_volume_m3};
    model::SoilCutState cut;
    for (std::size_t k = 0; k <= n; ++k) {
      TrajectorySample& s = out.table_[k];
      model::advance_cut(expected_soil, bucket, cut, s.tip_m);
      const PlaneVector direction =
          model::bucket_cutting_direction(s.bucket_angle_rad, nominal.bucket_attack_offset_rad);
      const model::SoilReaction reaction =
          model::soil_reaction(expected_soil, bucket, nominal.gravity_m_s2, cut, s.tip_m, direction);
      s.expected_force_on_tip_N = reaction.force_on_tip_N;
      s.expected_soil_volume_m3 = cut.volume_m3;
      s.expected_payload_kg = cut.mass_kg;
    }
    // The final rest pose: the end point with no motion.
    TrajectorySample& rest = out.table_[n];
    rest.theta_dot_rad_s.setZero();
    rest.theta_ddot_rad_s2.setZero();
    out.count_ = n + 1;
    out.period_s_ = period_s;
    result.status = TrajectoryStatus::ok;
    return result;
  }
};

TrajectoryBuild build_desired_trajectory(const model::ExcavatorParameters& nominal, const DiggingPathSpec& spec,
                                         const model::SoilProfile& expected_soil, double period_s,
                                         DesiredTrajectory& out) {
  return TrajectoryBuilder::build(nominal, spec, expected_soil, period_s, out);
}

}  // namespace excavator::control
