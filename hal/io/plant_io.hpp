#pragma once
/// The plant's port: what the plant (the simulator, or the machine's own I/O node) sees of the
/// bus, implemented by hal/link/plant_link over SocketCAN or the virtual bus: decoded,
/// E2E-checked commands, SYNC ticks and the controller's status in; sensor and status frames
/// out. Its pacing is the other port, plant_ticker.hpp.
#include <cstdint>

#include "hal/io/joint_space.hpp"
#include "hal/io/node_state.hpp"
#include "hal/io/sensor_reading.hpp"

namespace hal::io {

/// Everything received since the previous drain().
struct PlantInputs {
  bool command_received = false;
  CylinderForces command_N = CylinderForces::Zero();  ///< the latest accepted command
  int syncs_received = 0;
  std::uint32_t last_sync_tick = 0;  ///< the latest SYNC's tick
  bool controller_status_seen = false;
  ControllerState controller_state = ControllerState::boot;
  /// The fault the controller's latest status reported (its reason, when it is in safe_hold).
  FaultCode controller_fault = FaultCode::none;
  std::uint32_t rejected_frames = 0;  ///< since start, saturating
  std::uint32_t lost_frames = 0;
  FaultCode last_rejection = FaultCode::none;
  bool bus_off = false;
};

struct PlantStatusReport {
  PlantState state = PlantState::boot;
  FaultCode fault = FaultCode::none;
  std::uint32_t rejected_frames = 0;
  std::uint32_t lost_frames = 0;
  std::uint64_t cycle_overruns = 0;
};

class PlantIo {
 public:
  virtual ~PlantIo() = default;
  /// Drains every frame received since the last call, non-blocking.
  virtual void drain(PlantInputs& out) = 0;
  /// Blocks until a frame has arrived or `deadline_ns` has passed (lockstep); true if one did.
  /// `now_ns` is the loop clock as the caller last read it: the wait is measured from it, so
  /// that a wait reads no clock (a system call on some targets).
  virtual bool wait_for_input(std::int64_t deadline_ns, std::int64_t now_ns) = 0;
  /// Queues the sensor frames of subinterval `subinterval`; they go out at the next flush().
  /// All frames of one subinterval carry the same alive counter, subinterval mod 16, so that
  /// the receiver can tell which readings belong together (docs/PROTOCOL.md).
  virtual void send_sensors(const SensorReading& sensors, std::uint64_t subinterval) = 0;
  /// Puts every queued frame on the bus (one bus call where the backend can).
  virtual void flush() = 0;
  /// Queues the status frame behind the frames queued before it; it goes out at the next flush().
  virtual void send_status(const PlantStatusReport& status) = 0;
};

}  // namespace hal::io
