#pragma once
/// The controller firmware as every host program assembles it at start-up: the planned stroke,
/// the control law and its gains, the DigTask, the sample log and the DigControllerApp, and the
/// loop's settings, all from one configuration. excavator-controller runs it on a CAN bus,
/// `excavator-trace replay` against a recorded trace; one assembly keeps the two the same
/// firmware.
///
/// Start-up code: allocates (the plan's table, the log), throws SetupError (unplannable stroke)
/// or config::ConfigError (a controller transient no gains can meet). Not copyable or movable:
/// the parts keep references to each other.
#include <memory>
#include <vector>

#include "firmware/app/control_loop.hpp"
#include "firmware/app/controller_log.hpp"
#include "firmware/app/dig_controller_app.hpp"
#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/desired_trajectory.hpp"
#include "firmware/control/dig_task.hpp"
#include "firmware/control/digging_controller.hpp"

namespace excavator::program {

class ControllerAssembly {
 public:
  ControllerAssembly(const config::DigConfiguration& config, config::Scenario scenario);
  ControllerAssembly(const ControllerAssembly&) = delete;
  ControllerAssembly& operator=(const ControllerAssembly&) = delete;
  ControllerAssembly(ControllerAssembly&&) = delete;
  ControllerAssembly& operator=(ControllerAssembly&&) = delete;
  ~ControllerAssembly();

  [[nodiscard]] const config::DigConfiguration& config() const { return config_; }
  [[nodiscard]] const control::DesiredTrajectory& plan() const { return *plan_; }
  [[nodiscard]] const control::DiggingController& controller() const { return *controller_; }
  [[nodiscard]] app::DigControllerApp& app() { return *app_; }
  [[nodiscard]] const app::ControllerLog& log() const { return *log_; }
  /// The loop's settings in `mode`. Its safety net, max_ticks: the wait for the plant, the
  /// holds and the plan, and as much again.
  [[nodiscard]] app::LoopSettings loop_settings(app::LoopMode mode) const;

 private:
  config::DigConfiguration config_;  // the law keeps a reference to its nominal model
  std::unique_ptr<control::DesiredTrajectory> plan_;
  control::ControllerSettings settings_;
  std::unique_ptr<control::DiggingController> controller_;
  std::unique_ptr<control::DigTask> task_;
  std::vector<app::ControllerSampleRecord> log_storage_;
  std::unique_ptr<app::ControllerLog> log_;
  std::unique_ptr<app::DigControllerApp> app_;
};

}  // namespace excavator::program
