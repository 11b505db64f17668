#pragma once
/// A ControllerIo for tests, in the spirit of ros2_control's mock hardware: the bus traffic of
/// every read is scripted, and everything the controller sends is recorded.
///
/// Real time: read_sensors() call n hands over the traffic scripted for read n (default: a
/// complete sensor set and a PlantStatus `running`). Lockstep: read_next_sensor_set() answers
/// the wanted subinterval as scripted (default: it arrives, after round_trip_ns), but only
/// once a SYNC for it has been sent (as a plant would): a set that was never asked for times
/// out, and is counted in unrequested_set_waits(). The wait's budget is deadline − now (the
/// caller's clock reading, which may be older than the call): the answer comes in time when
/// its round trip fits the budget, and a timeout moves the fake clock by the budget from the
/// call's start (not at all for a budget already spent), as hal/link/controller_link's wait
/// does (hal/io/controller_io.hpp).
///
/// The snapshot is kept the way hal/link/controller_link keeps it: the last complete set's
/// values, the last plant state and the rejection and loss counters persist from read to
/// read; `complete`, `value_out_of_range`, `last_rejection` and `bus_off` describe this read.
/// A complete set's source_tick is the read index (real time) or the subinterval (lockstep).
///
/// Test code: allocates as it records.
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "hal/io/controller_io.hpp"
#include "tests/support/fake_loop_clock.hpp"
#include "tests/support/port_trace.hpp"

namespace excavator::test_support {

/// What reaches the controller between two reads.
struct SensorTraffic {
  /// Every sensor frame of one subinterval arrived and was accepted.
  bool complete_set = true;
  /// The values of that set; the io's current reading when absent.
  std::optional<hal::io::SensorReading> values;
  /// A PlantStatus frame arrived saying this.
  std::optional<hal::io::PlantState> plant_status = hal::io::PlantState::running;
  /// A frame with a good CRC carried a value outside its DBC range (counted as rejected).
  bool value_out_of_range = false;
  bool bus_off = false;
  /// Frames rejected for `rejection` (bad_crc or bad_counter) in this read, and frames lost.
  std::uint32_t rejected = 0;
  hal::io::FaultCode rejection = hal::io::FaultCode::none;
  std::uint32_t lost = 0;

  /// A complete set and a running plant: what a healthy plant sends every subinterval.
  static SensorTraffic healthy() { return {}; }
  /// Nothing at all (no plant on the bus, or a plant that stopped).
  static SensorTraffic silence();
  /// One frame of the subinterval rejected for `reason`, so the set is incomplete.
  static SensorTraffic rejected_frame(hal::io::FaultCode reason);
};

/// How the plant answers one lockstep request.
struct SetAnswer {
  hal::io::SensorSetStatus outcome = hal::io::SensorSetStatus::complete;
  SensorTraffic traffic;

  static SetAnswer arrives() { return {}; }
  /// One frame of the set rejected (bad CRC), the next subinterval's frames already there.
  static SetAnswer skipped();
  static SetAnswer times_out();
};

struct CommandRecord {
  hal::io::CylinderForces command_N = hal::io::CylinderForces::Zero();
  std::int64_t time_ns = 0;
  std::uint64_t reads_before = 0;  ///< sensor reads (of either kind) made before this command
};

struct SyncRecord {
  std::uint32_t first_tick = 0;
  std::uint32_t last_tick = 0;
  std::int64_t time_ns = 0;
  std::uint64_t reads_before = 0;
};

struct StatusRecord {
  hal::io::ControllerStatusReport report;
  std::int64_t time_ns = 0;
  std::uint64_t reads_before = 0;
};

struct SetRequest {
  std::uint64_t subinterval = 0;
  std::int64_t deadline_ns = 0;
  std::int64_t now_ns = 0;   ///< the caller's clock reading it measured the budget from
  std::int64_t time_ns = 0;  ///< when the wait began
  hal::io::SensorSetStatus answer = hal::io::SensorSetStatus::timeout;
};

class ScriptedControllerIo final : public hal::io::ControllerIo {
 public:
  /// `reading`: the values of every complete set unless the script says otherwise.
  ScriptedControllerIo(FakeLoopClock& clock, PortTrace& trace, const hal::io::SensorReading& reading);

  void read_sensors(hal::io::SensorSnapshot& out) override;
  hal::io::SensorSetStatus read_next_sensor_set(hal::io::SensorSnapshot& out, std::int64_t deadline_ns,
                                                std::int64_t now_ns, std::uint64_t subinterval) override;
  void send_command(const hal::io::CylinderForces& command_N) override;
  void send_syncs(std::uint32_t first_tick, std::uint32_t last_tick) override;
  void send_status(const hal::io::ControllerStatusReport& status) override;
  /// Counted only: the fake records every frame when it is sent, as if flushed at once.
  void flush() override { ++flushes_; }

  // --- the script (real time: by read index) -------------------------------------------------
  void set_default_traffic(const SensorTraffic& traffic) { default_traffic_ = traffic; }
  void script_read(std::uint64_t read_index, const SensorTraffic& traffic) { by_read_[read_index] = traffic; }
  /// Reads first..last (inclusive).
  void script_reads(std::uint64_t first, std::uint64_t last, const SensorTraffic& traffic);
  /// The values later complete sets carry.
  void set_reading(const hal::io::SensorReading& reading) { reading_ = reading; }
  /// Like excavator-plant, the fake answers the hand-over at the end of a dig: once the
  /// controller's status said `finished`, every later read that carries a plant status says
  /// `locked`. On by default; off for a plant that never answers.
  void answer_handover(bool answer) { answer_handover_ = answer; }
  /// Each read_sensors() call takes this long (the clock moves on after the read).
  void set_read_cost_ns(std::int64_t cost_ns) { read_cost_ns_ = cost_ns; }

  // --- the script (lockstep) -----------------------------------------------------------------
  /// How the plant answers requests for `subinterval` (every time it is asked).
  void script_set(std::uint64_t subinterval, const SetAnswer& answer) { by_subinterval_[subinterval] = answer; }
  /// How read_next_sensor_set() call number `call_index` is answered, whatever it asks for
  /// (overrides script_set; e.g. a plant that is not there yet).
  void script_set_call(std::uint64_t call_index, const SetAnswer& answer) { by_call_[call_index] = answer; }
  /// Time from the start of a wait to the arrival of a set that arrives.
  void set_round_trip_ns(std::int64_t round_trip_ns) { round_trip_ns_ = round_trip_ns; }

  // --- what the controller did -------------------------------------------------------------------
  const std::vector<CommandRecord>& commands() const { return commands_; }
  const std::vector<SyncRecord>& syncs() const { return syncs_; }
  const std::vector<StatusRecord>& statuses() const { return statuses_; }
  const std::vector<SetRequest>& set_requests() const { return set_requests_; }
  /// read_sensors() calls, and the clock at each.
  const std::vector<std::int64_t>& read_times() const { return read_times_; }
  std::uint64_t reads() const { return reads_; }
  std::uint64_t flushes() const { return flushes_; }
  /// Waits for a set no SYNC had asked for.
  std::uint64_t unrequested_set_waits() const { return unrequested_set_waits_; }
  /// True if some SYNC sent so far covers `tick`.
  bool synced(std::uint64_t tick) const;

 private:
  void apply(const SensorTraffic& traffic, std::int64_t source_tick, hal::io::SensorSnapshot& out);

  FakeLoopClock& clock_;
  PortTrace& trace_;
  hal::io::SensorReading reading_;
  SensorTraffic default_traffic_;
  std::map<std::uint64_t, SensorTraffic> by_read_;
  std::map<std::uint64_t, SetAnswer> by_subinterval_;
  std::map<std::uint64_t, SetAnswer> by_call_;
  std::int64_t read_cost_ns_ = 0;
  std::int64_t round_trip_ns_ = 0;
  bool answer_handover_ = true;
  bool handover_asked_ = false;    // a status said `finished`
  hal::io::SensorSnapshot state_;  // what persists between reads, as in the link
  std::uint64_t reads_ = 0;        // both kinds
  std::uint64_t realtime_reads_ = 0;
  std::uint64_t set_calls_ = 0;
  std::uint64_t unrequested_set_waits_ = 0;
  std::uint64_t flushes_ = 0;
  std::vector<CommandRecord> commands_;
  std::vector<SyncRecord> syncs_;
  std::vector<StatusRecord> statuses_;
  std::vector<SetRequest> set_requests_;
  std::vector<std::int64_t> read_times_;
};

}  // namespace excavator::test_support
