#pragma once
/// A real digging stroke, run once in closed loop before anything is timed, so that the
/// benchmarks time the controller and the plant at the states a real stroke visits rather than
/// at a made-up pose (the cost of the soil model, the saturation and the end-stop checks
/// depends on where the tip is).
///
/// Per control sample k it keeps what DigTask handed the controller, the command the
/// controller answered with, and the plant as it was right after that command was set. The
/// default configuration (config/default.toml) is used, so the figures belong to the paper's
/// experiment.
#include <cstddef>
#include <memory>
#include <vector>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/desired_trajectory.hpp"
#include "firmware/control/digging_controller.hpp"
#include "plant_sim/excavator_plant.hpp"

namespace excavator::bench {

struct RecordedDig {
  config::DigConfiguration config;
  config::Scenario scenario = config::Scenario::homogeneous;
  control::ControllerSettings settings;
  /// ~0.5 MB table: on the heap, as excavator-sim keeps it.
  std::unique_ptr<control::DesiredTrajectory> plan;
  /// Index k: the controller's input at sample k.
  std::vector<control::JointMeasurement> measurements;
  /// Index k: the cylinder forces commanded at sample k.
  std::vector<model::CylinderForces> commands_N;
  /// Index k: the plant right after sample k's command was set (before its subintervals ran).
  std::vector<plant::ExcavatorPlant> plants;

  int subintervals_per_sample() const { return config.timing.subintervals_per_sample(); }
};

/// The stroke of `scenario` with the full or the reduced controller model, recorded on first
/// use and kept for the whole process (the benchmarks only read it; there are four variants
/// at most). Aborts with a message if the default configuration cannot be run, since then no
/// figure would mean anything.
const RecordedDig& recorded_dig(config::Scenario scenario, model::CoriolisModel coriolis);

/// The samples timed one by one: at rest before the cut, the steep entry (fastest joints),
/// the deepest point of the drag (largest soil force), and the curl-out.
inline constexpr std::size_t kRepresentativeSamples[] = {0, 50, 100, 150};

}  // namespace excavator::bench
