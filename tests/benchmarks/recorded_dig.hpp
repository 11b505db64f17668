#pragma once
/// The default dig (config/default.toml), run once in closed loop before anything is timed, so
/// that the benchmarks time the controller and the plant at the states a real stroke visits:
/// per control sample k, what DigTask handed the controller and the plant as it was when that
/// sample's command arrived. Built on first use and kept for the whole process (benchmarks
/// only read it).
#include <cstddef>
#include <memory>
#include <vector>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/dig_task.hpp"
#include "plant_sim/excavator_plant.hpp"
#include "tools/common/config_file.hpp"

namespace excavator::bench {

struct RecordedDig {
  config::DigConfiguration config;
  control::ControllerSettings settings;
  std::unique_ptr<control::DesiredTrajectory> plan;  ///< ~0.5 MB table: heap, as in excavator-sim
  std::vector<control::JointMeasurement> measurements;  ///< index k: the controller's input at sample k
  std::vector<plant::ExcavatorPlant> plants;  ///< index k: the plant right after sample k's command was set
};

/// Records one stroke of `scenario` with the full or reduced controller model. The result is
/// not movable (the controller keeps a reference to `config.nominal`), hence the unique_ptr.
inline std::unique_ptr<RecordedDig> record_dig(config::Scenario scenario, model::CoriolisModel coriolis) {
  auto dig = std::make_unique<RecordedDig>();
  dig->config = tools::load_dig_configuration(std::nullopt);
  dig->config.controller.reduced_model = coriolis == model::CoriolisModel::neglected;
  if (!config::controller_settings(dig->config.controller, dig->settings)) return nullptr;
  dig->plan = std::make_unique<control::DesiredTrajectory>();
  const control::TrajectoryBuild build = control::build_desired_trajectory(
      dig->config.nominal, dig->config.trajectory, config::expected_soil(dig->config, scenario),
      dig->config.timing.sample_period_s, *dig->plan);
  if (build.status != control::TrajectoryStatus::ok) return nullptr;

  const control::DiggingController controller(dig->config.nominal, dig->settings);
  const int per_sample = dig->config.timing.subintervals_per_sample();
  control::DigTask task(controller, *dig->plan, per_sample, dig->config.timing.subinterval_s);
  plant::ExcavatorPlant plant(dig->config.plant, config::plant_soil(dig->config.soil, scenario),
                              dig->config.timing.subinterval_s, dig->plan->at(0).theta_rad);
  const std::size_t n = dig->plan->samples();
  dig->measurements.reserve(n);
  dig->plants.reserve(n);
  control::ControlOutput out;
  for (std::uint64_t tick = 0; tick < n * static_cast<std::uint64_t>(per_sample); ++tick) {
    const plant::PlantSensors sensed = plant.sensors();
    if (task.on_subinterval(tick, control::SensorReading{sensed.theta_rad, sensed.bucket_force}, out)) {
      plant.set_command(out.command_N);
      dig->measurements.push_back(task.last_measurement());
      dig->plants.push_back(plant);
    }
    plant.step();
  }
  return dig;
}

/// The samples timed one by one: at rest before the cut, the steep entry (fastest joints),
/// the deepest point of the drag (largest soil force), and the curl-out.
inline constexpr std::size_t kRepresentativeSamples[] = {0, 50, 100, 150};

}  // namespace excavator::bench
