#pragma once
/// Host-side pieces shared by the two bus programs (excavator-controller, excavator-plant)
/// and the report that merges their logs: opening SocketCAN with a side's listening blocks,
/// the stop flag set by SIGINT/SIGTERM, the logs as CSV, and the loop statistics as JSON.
/// Start-up and shut-down code: allocates, does I/O, throws std::runtime_error on failure.
#include <csignal>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "firmware/app/controller_log.hpp"
#include "firmware/app/loop_statistics.hpp"
#include "hal/can/linux/socket_can_bus.hpp"
#include "hal/link/protocol_ids.hpp"
#include "plant_sim/plant_log.hpp"

namespace excavator::tools {

/// Set to 1 by SIGINT or SIGTERM once install_stop_signals() ran.
extern volatile std::sig_atomic_t g_stop_requested;
void install_stop_signals();

/// Opens IFACE listening to `blocks`; throws BusUnavailable with the backend's message.
class BusUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
std::unique_ptr<hal::can::SocketCanBus> open_bus(const std::string& iface, std::span<const hal::link::IdBlock> blocks);

/// {"ticks": …, "wakeup_latency_us": {"p50","p99","max"}, "compute_us": {…},
///  "subinterval_overruns": …, "sample_deadline_misses": …}
std::string loop_statistics_json(const app::LoopStatistics& stats);

void write_controller_log(const std::filesystem::path& file, std::span<const app::ControllerSampleRecord> records);
std::vector<app::ControllerSampleRecord> read_controller_log(const std::filesystem::path& file);
void write_plant_log(const std::filesystem::path& file, std::span<const plant::PlantStepRecord> records);
std::vector<plant::PlantStepRecord> read_plant_log(const std::filesystem::path& file);

}  // namespace excavator::tools
