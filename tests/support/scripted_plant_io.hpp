#pragma once
/// A PlantIo for tests: the inputs of every drain() are scripted, and everything the plant
/// sends is recorded.
///
/// drain() call n hands over the traffic scripted for drain n (default: nothing). In lockstep
/// the plant first calls wait_for_input(deadline, now): it returns true when drain n has
/// scripted traffic (after input_latency_ns on the fake clock), and otherwise moves the clock
/// on by deadline − now (the wait is measured from the caller's reading, as in the link) and
/// returns false, as a silent bus would. The controller's status persists from
/// drain to drain and the rejection counters add up, as in hal/link/plant_link.
///
/// Test code: allocates as it records.
#include <csignal>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "hal/io/plant_io.hpp"
#include "tests/support/fake_loop_clock.hpp"
#include "tests/support/port_trace.hpp"

namespace excavator::test_support {

/// What reaches the plant before one drain.
struct PlantTraffic {
  std::optional<hal::io::CylinderForces> command_N;
  int syncs = 0;                     ///< SYNC frames received
  std::uint32_t last_sync_tick = 0;  ///< the latest one's tick
  std::optional<hal::io::ControllerState> controller_status;
  hal::io::FaultCode controller_fault = hal::io::FaultCode::none;  ///< with controller_status
  std::uint32_t rejected = 0;
  hal::io::FaultCode rejection = hal::io::FaultCode::none;
  std::uint32_t lost = 0;
  bool bus_off = false;

  bool empty() const {
    return !command_N && syncs == 0 && !controller_status && rejected == 0 && lost == 0 && !bus_off;
  }
  static PlantTraffic command(const hal::io::CylinderForces& command_N);
  /// `count` SYNCs, the last for `last_tick` (a lockstep burst).
  static PlantTraffic sync_burst(int count, std::uint32_t last_tick);
};

struct SentSensors {
  std::uint64_t subinterval = 0;
  hal::io::SensorReading reading;
  std::int64_t time_ns = 0;
  std::uint64_t drains_before = 0;
};

struct SentPlantStatus {
  hal::io::PlantStatusReport report;
  std::int64_t time_ns = 0;
  std::uint64_t drains_before = 0;
};

class ScriptedPlantIo final : public hal::io::PlantIo {
 public:
  ScriptedPlantIo(FakeLoopClock& clock, PortTrace& trace) : clock_(clock), trace_(trace) {}

  void drain(hal::io::PlantInputs& out) override;
  bool wait_for_input(std::int64_t deadline_ns, std::int64_t now_ns) override;
  void send_sensors(const hal::io::SensorReading& sensors, std::uint64_t subinterval) override;
  void flush() override;
  void send_status(const hal::io::PlantStatusReport& status) override;

  // --- the script ---------------------------------------------------------------------------
  void script_drain(std::uint64_t drain_index, const PlantTraffic& traffic) { by_drain_[drain_index] = traffic; }
  void set_input_latency_ns(std::int64_t latency_ns) { input_latency_ns_ = latency_ns; }
  /// A safety net: once `drains` drains have been made, sets *stop (the node's stop request),
  /// so that a node that would never end on its own ends the test instead of hanging it.
  void stop_after(std::uint64_t drains, volatile std::sig_atomic_t* stop) {
    stop_after_drains_ = drains;
    stop_ = stop;
  }

  // --- what the plant did ---------------------------------------------------------------------
  std::uint64_t drains() const { return drains_; }
  std::uint64_t waits() const { return waits_; }
  const std::vector<SentSensors>& sensors_sent() const { return sensors_; }
  const std::vector<SentPlantStatus>& statuses() const { return statuses_; }
  /// Sensor sets queued before each flush() (flushes with nothing queued included).
  const std::vector<std::uint64_t>& flushed_sets() const { return flushed_sets_; }

 private:
  FakeLoopClock& clock_;
  PortTrace& trace_;
  std::map<std::uint64_t, PlantTraffic> by_drain_;
  std::int64_t input_latency_ns_ = 0;
  std::uint64_t stop_after_drains_ = 0;
  volatile std::sig_atomic_t* stop_ = nullptr;
  hal::io::PlantInputs sticky_;  // controller status and counters
  std::uint64_t drains_ = 0;
  std::uint64_t waits_ = 0;
  std::uint64_t queued_ = 0;
  std::vector<SentSensors> sensors_;
  std::vector<SentPlantStatus> statuses_;
  std::vector<std::uint64_t> flushed_sets_;
};

}  // namespace excavator::test_support
