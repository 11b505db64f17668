#include "tests/scenarios/dig_loop.hpp"

#include <stdexcept>
#include <string>

namespace excavator::scenario_tests {

DigLoop::DigLoop(const config::DigConfiguration& config, config::Scenario scenario)
    : config_(config), plan_(std::make_unique<control::DesiredTrajectory>()) {
  const control::TrajectoryBuild build =
      control::build_desired_trajectory(config_.nominal, config_.trajectory, config::expected_soil(config_, scenario),
                                        config_.timing.sample_period_s, *plan_);
  if (build.status != control::TrajectoryStatus::ok) {
    throw std::runtime_error(std::string("cannot plan the stroke: ") + control::to_string(build.status));
  }
  if (!config::controller_settings(config_.controller, settings_)) {
    throw std::runtime_error("invalid controller transient specification");
  }
  controller_ = std::make_unique<control::DiggingController>(config_.nominal, settings_);
  task_ = std::make_unique<control::DigTask>(*controller_, *plan_, config_.timing.subintervals_per_sample(),
                                             config_.timing.subinterval_s, config_.timing.hold_before_dig_samples);
  plant_ = std::make_unique<plant::ExcavatorPlant>(config_.plant, config::plant_soil(config_.soil, scenario),
                                                   config_.timing.subinterval_s, plan_->at(0).theta_rad);
}

DigLoopOutcome DigLoop::run() {
  DigLoopOutcome outcome;
  // The hold at the start pose first (as run_simulation runs it), then every plan sample.
  const auto samples = static_cast<std::uint64_t>(plan_->samples()) + static_cast<std::uint64_t>(task_->hold_samples());
  const auto ticks = samples * static_cast<std::uint64_t>(config_.timing.subintervals_per_sample());
  control::ControlOutput out;
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    const hal::io::SensorReading sensed = plant_->sensors();
    const hal::io::SensorReading reading{sensed.theta_rad, sensed.bucket_force};
    if (task_->on_subinterval(tick, reading, out)) {
      plant_->set_command(out.command_N);
      ++outcome.samples_commanded;
      if (!task_->holding()) ++outcome.plan_samples_commanded;
      if (out.status != control::ControlStatus::ok) ++outcome.fault_samples;
      outcome.last_command_N = out.command_N;
    }
    plant_->step();
  }
  outcome.soil_volume_m3 = plant_->cut().volume_m3;
  outcome.final_theta_rad = plant_->state().theta_rad;
  return outcome;
}

}  // namespace excavator::scenario_tests
