#pragma once
/// The order of every call the test doubles of tests/support receive, on one list shared by
/// the fake clock and the scripted ports, so that a test can check sequences that span both
/// ("a yield between two caught-up ticks", "SYNC(k) before the wait for set k", "the command
/// of sample k before SYNC(k + 1)").
///
/// Test code: allocates as it records.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace excavator::test_support {

enum class PortCall : std::uint8_t {
  // LoopClock
  sleep_until,
  yield,
  // ControllerIo
  read_sensors,
  read_sensor_set,
  send_command,
  send_syncs,
  send_status,
  // PlantIo and PlantTicker
  plant_drain,
  plant_wait_for_input,
  plant_send_sensors,
  plant_flush,
  plant_send_status,
  ticker_wait_next,
};

std::string_view to_string(PortCall call);

struct TraceEntry {
  PortCall call = PortCall::sleep_until;
  std::int64_t time_ns = 0;  ///< the fake clock when the call was made
  /// Call-specific arguments: sleep target; read_sensor_set's subinterval; send_syncs' first
  /// and last tick; plant_send_sensors' subinterval; ticker periods. 0 otherwise.
  std::uint64_t first = 0;
  std::uint64_t last = 0;
};

class PortTrace {
 public:
  void add(PortCall call, std::int64_t time_ns, std::uint64_t first = 0, std::uint64_t last = 0) {
    entries_.push_back({call, time_ns, first, last});
  }
  const std::vector<TraceEntry>& entries() const { return entries_; }
  std::size_t count(PortCall call) const;
  /// Indices into entries() of every call of kind `call`, in order.
  std::vector<std::size_t> positions(PortCall call) const;

 private:
  std::vector<TraceEntry> entries_;
};

}  // namespace excavator::test_support
