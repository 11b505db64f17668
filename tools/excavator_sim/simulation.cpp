#include "tools/excavator_sim/simulation.hpp"

#include <array>
#include <memory>
#include <string>

#include "firmware/control/dig_task.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/program/stroke_plan.hpp"
#include "hal/link/bus_round_trip.hpp"
#include "hal/os/allocation_counter.hpp"
#include "plant_sim/excavator_plant.hpp"
#include "plant_sim/plant_log.hpp"
#include "tools/common/paper_reference.hpp"

namespace excavator::tools {

SimulationRun run_simulation(const config::DigConfiguration& config, config::Scenario scenario) {
  // Initialisation: everything that allocates happens here, before the loop.
  const std::unique_ptr<control::DesiredTrajectory> plan = program::plan_stroke(config, scenario);
  control::ControllerSettings settings;
  if (!config::controller_settings(config.controller, settings)) {
    throw program::SetupError("invalid controller transient specification");
  }
  const control::DiggingController controller(config.nominal, settings);
  const int per_sample = config.timing.subintervals_per_sample();
  control::DigTask task(controller, *plan, per_sample, config.timing.subinterval_s,
                        config.timing.hold_before_dig_samples);
  plant::ExcavatorPlant plant(config.plant, config::plant_soil(config.soil, scenario), config.timing.subinterval_s,
                              plan->at(0).theta_rad);

  SimulationRun run;
  const std::size_t n = plan->samples();
  run.rows.reserve(n);
  // The hold before the stroke runs too (its samples are not logged), so that this run and the
  // controller on the bus see the same machine from the first tick on.
  const std::uint64_t ticks = static_cast<std::uint64_t>(n + static_cast<std::size_t>(task.hold_samples())) *
                              static_cast<std::uint64_t>(per_sample);

  const std::uint64_t allocations_before = hal::os::heap_allocations();
  control::ControlOutput out;
  std::array<plant::PlantStepRecord, 1> truth_storage;
  hal::io::SensorReading reading;  // a reading the bus could not carry leaves the last one
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    // Readings and commands take the bus's path through the DBC codec, as in the HIL run.
    if (!hal::link::round_trip_sensors(plant.sensors(), reading)) ++run.unencodable_frames;
    if (task.on_subinterval(tick, reading, out)) {
      model::CylinderForces command_N = out.command_N;
      if (!hal::link::round_trip_command(out.command_N, command_N)) ++run.unencodable_frames;
      plant.set_command(command_N);
      if (out.saturated_cylinders > 0) ++run.saturated_commands;
      if (out.status != control::ControlStatus::ok) ++run.fault_samples;
      if (task.holding()) {
        plant.step();
        continue;
      }
      const control::TrajectorySample& d = plan->at(static_cast<std::size_t>(task.last_plan_sample()));
      // The plant's state as excavator-plant logs it on the bus (PlantLog::append), so that
      // this row and the HIL report's are filled from the same record by the same function.
      plant::PlantLog(truth_storage).append(plant, 0);
      // Within the reserved capacity: no allocation.
      run.rows.push_back(sample_record(d, out, truth_storage[0], config.nominal.bucket.mass_kg));
    }
    plant.step();
  }
  const std::uint64_t allocations_after = hal::os::heap_allocations();

  run.end_stop_hits = plant.end_stop_hits();
  DigSummary& s = run.summary;
  s.scenario = config::to_string(scenario);
  s.sample_period_s = config.timing.sample_period_s;
  s.subinterval_s = config.timing.subinterval_s;
  s.reduced_model = config.controller.reduced_model;
  s.paper_error_norm_over_n_rad = paper_error_norm_over_n_rad(scenario);
  summarise_errors(run.rows, s);
  s.soil_volume_m3 = plant.cut().volume_m3;
  s.heap_allocations_in_loop = allocations_after - allocations_before;
  return run;
}

}  // namespace excavator::tools
