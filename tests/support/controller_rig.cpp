#include "tests/support/controller_rig.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "firmware/config/config_file.hpp"

namespace excavator::test_support {

const config::DigConfiguration& default_configuration() {
  static const config::DigConfiguration defaults = config::load_dig_configuration(std::nullopt);
  return defaults;
}

const config::DigConfiguration& stand_still_plant_configuration() {
  static const config::DigConfiguration widened = [] {
    config::DigConfiguration c = default_configuration();
    c.runtime.following_error_limit_rad = 10.0;  // more than any joint's range of travel
    return c;
  }();
  return widened;
}

std::unique_ptr<control::DesiredTrajectory> plan_stroke(const config::DigConfiguration& config,
                                                        config::Scenario scenario) {
  auto plan = std::make_unique<control::DesiredTrajectory>();  // a large table: heap, not stack
  const control::TrajectoryBuild build = control::build_desired_trajectory(
      config.nominal, config.trajectory, config::expected_soil(config, scenario), config.timing.sample_period_s, *plan);
  if (build.status != control::TrajectoryStatus::ok) {
    throw std::runtime_error(std::string("cannot plan the stroke: ") + control::to_string(build.status) +
                             " at sample " + std::to_string(build.failed_sample));
  }
  return plan;
}

ControllerRig::ControllerRig(const config::DigConfiguration& config, const RigOptions& options)
    : config_(config),
      controller_model_(options.controller_model.value_or(config.nominal)),
      plan_(plan_stroke(config_, options.scenario)) {
  if (!config::controller_settings(config_.controller, settings_)) {
    throw std::runtime_error("invalid controller transient specification");
  }
  controller_ = std::make_unique<control::DiggingController>(controller_model_, settings_);
  const int per_sample = config_.timing.subintervals_per_sample();
  task_ = std::make_unique<control::DigTask>(*controller_, *plan_, per_sample, config_.timing.subinterval_s,
                                             config_.timing.hold_before_dig_samples);
  // As excavator-controller sizes it: the hold, the plan, the hold after it, and a margin.
  log_storage_.resize(plan_->samples() + static_cast<std::size_t>(config_.timing.hold_before_dig_samples) +
                      static_cast<std::size_t>(config_.timing.hold_after_dig_samples) + 16);
  log_ = std::make_unique<app::ControllerLog>(log_storage_);
  app_ = std::make_unique<app::DigControllerApp>(*task_, *log_, config_.timing, config_.runtime,
                                                 config_.nominal.joint_limits);
}

hal::io::SensorReading ControllerRig::start_reading() const {
  hal::io::SensorReading reading;
  reading.theta_rad = plan_->at(0).theta_rad;
  return reading;
}

}  // namespace excavator::test_support
