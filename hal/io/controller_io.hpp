#pragma once
/// The controller's port: what the firmware sees of the bus (the loop's clock is the other
/// port, loop_clock.hpp).
///
/// The firmware calls only these interfaces, never the OS. hal/link/controller_link implements
/// them over a CAN bus (SocketCAN or the in-process virtual bus) and decodes and checks every
/// frame (E2E CRC and alive counter, DBC ranges) before anything here sees a value; tests use
/// scripted fakes. Implementations must not allocate or block in these calls unless stated.
#include <cstdint>

#include "hal/io/joint_space.hpp"
#include "hal/io/node_state.hpp"
#include "hal/io/sensor_reading.hpp"

namespace hal::io {

/// The sensor side of one subinterval, as the HAL hands it over after draining the bus.
struct SensorSnapshot {
  /// An accepted frame of every sensor message (both encoder frames and the force frame)
  /// arrived since the previous read_sensors(): the watchdog's notion of "sensor frames".
  bool complete = false;
  /// The latest accepted values (valid once `ever_complete`); source_tick is the plant
  /// subinterval they were measured at, counted from the plant's alive counters.
  SensorReading reading;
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
  /// Real time: flushes, then drains every frame received since the last call, non-blocking.
  virtual void read_sensors(SensorSnapshot& out) = 0;
  /// Lockstep: flushes, then receives frames until the complete sensor set of plant subinterval
  /// `subinterval` (its encoder and force frames) has been taken, a frame of a later
  /// subinterval shows that this one will not complete (a frame of it was rejected), or
  /// `deadline_ns` (on the loop's clock) has passed; hands over like read_sensors(). Frames
  /// of later subintervals, which a pipelined plant may already have sent, stay queued (or
  /// staged, for the one that showed the wanted set incomplete). `now_ns` is the loop clock
  /// as the caller last read it (not after this call), and deadline_ns − now_ns the budget of
  /// a wait: the first wait lasts at most that, and so does every wait after one that
  /// brought frames but not the whole set (a set arriving in pieces): the budget bounds the
  /// plant's silence, not the sum of the waits. Only a wait that ended with nothing (its
  /// timeout, a signal) reads the clock, and the call ends once `deadline_ns` has passed. So a
  /// call that finds its set already received, or waits for it once, reads no clock (a clock
  /// read is a system call on some targets).
  virtual SensorSetStatus read_next_sensor_set(SensorSnapshot& out, std::int64_t deadline_ns, std::int64_t now_ns,
                                               std::uint64_t subinterval) = 0;
  /// The send calls queue their frames, in call order; flush() puts them on the bus, so that
  /// one tick's or one lockstep sample's frames take one bus call (one system call on
  /// SocketCAN). The real-time loop flushes at the end of each tick; both reads flush first,
  /// so in lockstep a sample's command, status and the next SYNC burst go out together, just
  /// before the wait for the plant's answer.
  virtual void send_command(const CylinderForces& command_N) = 0;
  /// SYNC frames for ticks first..last, in order.
  virtual void send_syncs(std::uint32_t first_tick, std::uint32_t last_tick) = 0;
  virtual void send_status(const ControllerStatusReport& status) = 0;
  /// Sends every queued frame (nothing when none is queued: no bus call).
  virtual void flush() = 0;
};

}  // namespace hal::io
