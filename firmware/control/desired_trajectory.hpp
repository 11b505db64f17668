#pragma once
/// The desired digging stroke (the paper's Figure 4) as a table of control samples.
///
/// A smooth Cartesian path of the tip, from `start_m` down to `depth_m` below the straight line
/// start → end, dragged towards the machine and curled out at `end_m`:
///     x(u) = x0 + (x1 − x0)·u,   z(u) = z0 + (z1 − z0)·u − depth·(1 − |2u − 1|^p),  u ∈ [0, 1],
/// with an even exponent p (4 by default: a steep entry, a flat drag, a steep exit), and
/// u(t) the minimum-jerk law 10τ³ − 15τ⁴ + 6τ⁵ over `duration_s` (zero velocity and
/// acceleration at both ends). The bucket angle θ234 is the path's tangent angle plus the
/// bucket's attack offset, so the bucket cuts along its path. As in the paper, joint positions
/// come from inverse kinematics at every sample and velocities and accelerations from
/// first-order forward differences.
///
/// The table also carries what the controller expects of the soil along the plan (Eq. (3) on
/// the desired path): the tip force F^d and the soil volume and mass in the bucket.
///
/// Built once at initialisation into caller-provided storage (no heap); the control loop only
/// reads it.
#include <array>
#include <cstddef>

#include "firmware/model/excavator_parameters.hpp"
#include "firmware/model/inverse_kinematics.hpp"
#include "firmware/model/soil_reaction.hpp"

namespace excavator::control {

using model::JointVector;
using model::PlaneVector;

struct DiggingPathSpec {
  PlaneVector start_m = PlaneVector::Zero();
  PlaneVector end_m = PlaneVector::Zero();
  double depth_m = 0.0;
  int depth_profile_exponent = 4;  ///< even, ≥ 2
  double duration_s = 0.0;
};

struct TrajectorySample {
  double time_s = 0.0;
  JointVector theta_rad = JointVector::Zero();
  JointVector theta_dot_rad_s = JointVector::Zero();
  JointVector theta_ddot_rad_s2 = JointVector::Zero();
  PlaneVector tip_m = PlaneVector::Zero();
  double bucket_angle_rad = 0.0;
  PlaneVector expected_force_on_tip_N = PlaneVector::Zero();  ///< F^d in the base frame
  double expected_soil_volume_m3 = 0.0;
  double expected_payload_kg = 0.0;
};

/// Largest plan the firmware holds: 20 s at 0.01 s. The table is static storage, sized here.
inline constexpr std::size_t kMaxTrajectorySamples = 2048;

enum class TrajectoryStatus {
  ok,
  invalid_spec,          ///< non-positive duration or period, odd/too small exponent, non-finite numbers
  too_many_samples,      ///< duration / period exceeds kMaxTrajectorySamples − 1
  unreachable_target,    ///< inverse kinematics found no pose at `failed_sample`
  joint_limit_violated,  ///< the pose at `failed_sample` leaves the joint limits
};

[[nodiscard]] const char* to_string(TrajectoryStatus status);

/// N controlled samples k = 0..N−1 (N = duration / period) plus the final rest pose at k = N.
class DesiredTrajectory {
 public:
  [[nodiscard]] std::size_t samples() const { return count_ == 0 ? 0 : count_ - 1; }  ///< N
  [[nodiscard]] double sample_period_s() const { return period_s_; }
  /// Sample k; indices past N return the final rest pose (the plan holds its end point).
  [[nodiscard]] const TrajectorySample& at(std::size_t k) const { return table_[k < count_ ? k : count_ - 1]; }

 private:
  friend struct TrajectoryBuilder;
  friend struct TaughtTrajectoryBuilder;  // taught_trajectory.hpp: a plan an operator taught
  std::array<TrajectorySample, kMaxTrajectorySamples> table_{};
  std::size_t count_ = 0;
  double period_s_ = 0.0;
};

struct TrajectoryBuild {
  TrajectoryStatus status = TrajectoryStatus::invalid_spec;
  std::size_t failed_sample = 0;
  int violated_joint = -1;
};

/// Fills `out` with the plan for `spec` on the nominal excavator, sampled every `period_s`,
/// with the expected soil reaction of `expected_soil`. O(N); no heap.
[[nodiscard]] TrajectoryBuild build_desired_trajectory(const model::ExcavatorParameters& nominal,
                                                       const DiggingPathSpec& spec,
                                                       const model::SoilProfile& expected_soil, double period_s,
                                                       DesiredTrajectory& out);

/// The path point and its (unnormalised) tangent at path parameter u ∈ [0, 1].
struct PathPoint {
  PlaneVector position_m = PlaneVector::Zero();
  PlaneVector tangent_m = PlaneVector::Zero();  ///< ∂position/∂u
};
[[nodiscard]] PathPoint digging_path_point(const DiggingPathSpec& spec, double u);

/// Minimum-jerk progress u(t) ∈ [0, 1] (clamped outside [0, duration]).
[[nodiscard]] double minimum_jerk_progress(double t_s, double duration_s);

}  // namespace excavator::control
