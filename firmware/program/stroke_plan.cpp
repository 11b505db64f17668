#include "firmware/program/stroke_plan.hpp"

#include <string>

namespace excavator::program {

std::unique_ptr<control::DesiredTrajectory> plan_stroke(const config::DigConfiguration& config,
                                                        config::Scenario scenario) {
  auto plan = std::make_unique<control::DesiredTrajectory>();  // large table: heap, not stack
  const control::TrajectoryBuild build = control::build_desired_trajectory(
      config.nominal, config.trajectory, config::expected_soil(config, scenario), config.timing.sample_period_s, *plan);
  if (build.status != control::TrajectoryStatus::ok) {
    throw SetupError(
        std::string("cannot plan the stroke: ") + control::to_string(build.status) + " at sample " +
        std::to_string(build.failed_sample) +
        (build.violated_joint >= 0 ? " (joint theta" + std::to_string(build.violated_joint + 2) + ")" : "") +
        "; check trajectory.start_m, trajectory.end_m, trajectory.depth_m and the model's link lengths"
        " and joint limits");
  }
  return plan;
}

}  // namespace excavator::program
