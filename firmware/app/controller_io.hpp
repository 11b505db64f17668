#pragma once
/// What the firmware sees of the world: the controller's side of the HAL and a clock.
///
/// The firmware calls only these interfaces, never the OS. The HAL implements them over
/// SocketCAN (hal/link/controller_link) or an in-process virtual bus (tests), and decodes
/// and checks every frame (E2E CRC and alive counter, DBC ranges) before anything here sees
/// a value. Implementations must not allocate or block in these calls unless stated.
#include <cstdint>

#include "firmware/app/controller_state.hpp"
#include "firmware/control/dig_task.hpp"

namespace excavator::app {

/// The sensor side of one subinterval, as the HAL hands it over after draining the bus.
struct SensorSnapshot {
  /// An accepted frame of every sensor message (both encoder frames and the force frame)
  /// arrived since the previous read_sensors(): the watchdog's notion of "sensor frames".
  bool complete = false;
  /// The latest accepted values (valid once `ever_complete`); source_tick is the plant
  /// subinterval they were measured at, counted from the plant's alive counters.
  control::SensorReading reading;
  bool ever_complete = false;
  /// A frame with a good CRC carried a value outside its DBC range (the frame is rejected).
  bool value_out_of_range = false;
  /// Since start, saturating: frames rejected (bad CRC, stale or out-of-sequence counter,
  /// wrong length, value out of range, foreign ID) and frames lost per counter gaps.
  std::uint32_t rejected_frames = 0;
  std::uint32_t lost_frames = 0;
  /// The most specific rejection reason seen in this read (bad_crc, bad_counter,
  /// value_out_of_range) or none: reported in the status frame, not latched.
  FaultCode last_rejection = FaultCode::none;
  bool plant_status_seen = false;
  PlantState plant_state = PlantState::boot;
  bool bus_off = false;
};

enum class SensorSetStatus : std::uint8_t {
  complete,  ///< the set of the requested subinterval was taken
  skipped,   ///< the plant has moved past it, the set is incomplete (the tick counts as missing)
  timeout,   ///< nothing more arrived before the deadline
};

/// The controller's heartbeat, as the status frame carries it.
struct ControllerStatusReport {
  ControllerState state = ControllerState::boot;
  FaultCode fault = FaultCode::none;
  std::uint32_t rejected_frames = 0;
  std::uint32_t lost_frames = 0;
  std::uint64_t cycle_overruns = 0;
};

class ControllerIo {
 public:
  virtual ~ControllerIo() = default;
  /// Real time: drains every frame received since the last call, non-blocking.
  virtual void read_sensors(SensorSnapshot& out) = 0;
  /// Lockstep: receives frames until the complete sensor set of plant subinterval
  /// `subinterval` (its encoder and force frames) has been taken, a frame of a later
  /// subinterval shows that this one will not complete (a frame of it was rejected), or
  /// `deadline_ns` (on the loop's clock) has passed; hands over like read_sensors(). Frames
  /// of later subintervals, which a pipelined plant may already have sent, stay queued (or
  /// staged, for the one that showed the wanted set incomplete).
  virtual SensorSetStatus read_next_sensor_set(SensorSnapshot& out, std::int64_t deadline_ns,
                                               std::uint64_t subinterval) = 0;
  virtual void send_command(const model::CylinderForces& command_N) = 0;
  /// SYNC frames for ticks first..last, in order (one bus call where the backend can).
  virtual void send_syncs(std::uint32_t first_tick, std::uint32_t last_tick) = 0;
  virtual void send_status(const ControllerStatusReport& status) = 0;
};

/// A monotonic clock the loop is paced by (CLOCK_MONOTONIC on Linux; a fake in tests).
class LoopClock {
 public:
  virtual ~LoopClock() = default;
  virtual std::int64_t now_ns() = 0;
  /// Sleeps until the absolute time `t_ns` (returns at once when it has passed).
  virtual void sleep_until(std::int64_t t_ns) = 0;
  /// Lets other runnable processes go first (used between caught-up ticks, so that a plant
  /// that was delayed by the same hiccup can deliver its frames).
  virtual void yield() = 0;
};

}  // namespace excavator::app
