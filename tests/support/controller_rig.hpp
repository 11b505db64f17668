#pragma once
/// The controller firmware as excavator-controller builds it (firmware/linux), minus the bus
/// and the OS: the configuration, the planned stroke, the control law, the DigTask, the log
/// and the DigControllerApp, ready for a test to drive through scripted ports.
///
/// Test code: allocates and throws at construction (like the program's start-up).
#include <memory>
#include <optional>
#include <vector>

#include "firmware/app/controller_log.hpp"
#include "firmware/app/dig_controller_app.hpp"
#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/desired_trajectory.hpp"
#include "firmware/control/dig_task.hpp"
#include "firmware/control/digging_controller.hpp"

namespace excavator::test_support {

/// config/default.toml as every program loads it without --config (loaded once).
const config::DigConfiguration& default_configuration();

/// The defaults for a scripted plant that stands still (tests/support/scripted_controller_io):
/// its readings never follow the plan, so the following-error supervision
/// (runtime.following_error_limit_rad) is widened beyond any joint's travel. The tests of that
/// supervision use default_configuration().
const config::DigConfiguration& stand_still_plant_configuration();

/// The stroke of `scenario` planned on config.nominal. Throws std::runtime_error naming the
/// planner's status when it cannot be planned.
std::unique_ptr<control::DesiredTrajectory> plan_stroke(const config::DigConfiguration& config,
                                                        config::Scenario scenario);

struct RigOptions {
  config::Scenario scenario = config::Scenario::homogeneous;
  /// The model the control law computes with, when a test needs it to differ from
  /// config.nominal (the plan is always planned on config.nominal). A model the
  /// configuration loader would refuse (e.g. a Γ that vanishes inside the joint box) can only
  /// be made this way.
  std::optional<model::ExcavatorParameters> controller_model;
};

class ControllerRig {
 public:
  /// Throws std::runtime_error when the stroke cannot be planned or the gains not designed.
  explicit ControllerRig(const config::DigConfiguration& config, const RigOptions& options = {});

  const config::DigConfiguration& config() const { return config_; }
  const control::DesiredTrajectory& plan() const { return *plan_; }
  app::DigControllerApp& app() { return *app_; }
  const app::ControllerLog& log() const { return *log_; }
  /// The plan's start pose, no force: what the machine settled at the start of the stroke reports.
  hal::io::SensorReading start_reading() const;

 private:
  config::DigConfiguration config_;
  model::ExcavatorParameters controller_model_;  // the control law keeps a reference to it
  std::unique_ptr<control::DesiredTrajectory> plan_;
  control::ControllerSettings settings_;
  std::unique_ptr<control::DiggingController> controller_;
  std::unique_ptr<control::DigTask> task_;
  std::vector<app::ControllerSampleRecord> log_storage_;
  std::unique_ptr<app::ControllerLog> log_;
  std::unique_ptr<app::DigControllerApp> app_;
};

}  // namespace excavator::test_support
