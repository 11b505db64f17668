#pragma once
/// The closed loop of one stroke with its construction and its loop apart: the firmware's DigTask
/// commanding the simulated plant every sample and reading it every subinterval, the data flow of
/// run_simulation. Everything that may allocate (the plan, the controller, the plant) is built by
/// the constructor, so a test can watch the heap, or Eigen's allocator, around run() alone.
#include <cstdint>
#include <memory>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/dig_task.hpp"
#include "plant_sim/excavator_plant.hpp"

namespace excavator::scenario_tests {

/// What a run did, so a test can tell a full dig from a loop that did nothing.
struct DigLoopOutcome {
  std::uint64_t samples_commanded = 0;       ///< the start-pose hold and the plan
  std::uint64_t plan_samples_commanded = 0;  ///< the plan alone: N
  std::uint64_t fault_samples = 0;
  double soil_volume_m3 = 0.0;
  model::JointVector final_theta_rad = model::JointVector::Zero();
  model::CylinderForces last_command_N = model::CylinderForces::Zero();
};

class DigLoop {
 public:
  /// Builds the plan and every object of the loop. Throws std::runtime_error when the plan
  /// cannot be built or the controller specification is invalid.
  DigLoop(const config::DigConfiguration& config, config::Scenario scenario);

  /// Every subinterval of the stroke: the configured hold at the start pose, then the N plan
  /// samples, each of `subintervals_per_sample` plant steps. Allocates nothing.
  DigLoopOutcome run();

 private:
  config::DigConfiguration config_;  // the controller keeps a reference to config_.nominal
  std::unique_ptr<control::DesiredTrajectory> plan_;
  control::ControllerSettings settings_;
  std::unique_ptr<control::DiggingController> controller_;
  std::unique_ptr<control::DigTask> task_;
  std::unique_ptr<plant::ExcavatorPlant> plant_;
};

}  // namespace excavator::scenario_tests
