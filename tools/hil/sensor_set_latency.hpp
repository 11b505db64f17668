#pragma once
/// How old the sensor readings were that the controller's commands were computed from, in a
/// real-time run over the bus: for each logged command, from the subinterval its reading was
/// measured at (the plant's log: that subinterval's scheduled time) to the moment the command
/// went out (the controller's log), both on CLOCK_MONOTONIC of the one machine both ran on.
/// It is the delay the bus, the two schedules and the control step add between measuring and
/// acting, the one the robust law's lag compensation has to cover (docs/CONTROL.md).
///
/// The reading's subinterval is known from its alive counter, modulo 16: the plant's sensor
/// frames of subinterval s carry counter s mod 16 (one set per subinterval from its first),
/// so the reading used is the latest subinterval congruent to the command's source_tick that
/// was scheduled no later than the command. A plant that skipped sets on purpose
/// (excavator-plant --fault-silence-sensors) breaks that congruence: no figure for such runs.
#include <cstddef>
#include <span>

#include "firmware/app/controller_log.hpp"
#include "plant_sim/plant_log.hpp"

namespace excavator::tools {

struct SensorSetLatency {
  std::size_t commands = 0;  ///< commands measured (those whose reading was found)
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};

/// The latencies of `commands` (the controller's sample log, in time order) against `plant`
/// (its subinterval log, in step order). Commands whose reading is older than 16 subintervals
/// before them, or newer than the command, are not counted. Start-up code: allocates.
[[nodiscard]] SensorSetLatency sensor_set_latency(std::span<const app::ControllerSampleRecord> commands,
                                                  std::span<const plant::PlantStepRecord> plant);

}  // namespace excavator::tools
