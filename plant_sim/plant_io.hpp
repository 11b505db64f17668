#pragma once
/// What the plant-simulator process sees of the bus (implemented by hal/link/plant_link over
/// SocketCAN or the virtual bus): decoded, E2E-checked commands, SYNC ticks and the
/// controller's status in; sensor and status frames out.
#include <cstdint>

#include "firmware/app/controller_state.hpp"
#include "plant_sim/excavator_plant.hpp"

namespace excavator::plant {

/// Everything received since the previous drain().
struct PlantInputs {
  bool command_received = false;
  CylinderForces command_N = CylinderForces::Zero();  ///< the latest accepted command
  int syncs_received = 0;
  std::uint32_t last_sync_tick = 0;                   ///< the latest SYNC's tick
  bool controller_status_seen = false;
  app::ControllerState controller_state = app::ControllerState::boot;
  std::uint32_t rejected_frames = 0;  ///< since start, saturating
  std::uint32_t lost_frames = 0;
  app::FaultCode last_rejection = app::FaultCode::none;
  bool bus_off = false;
};

struct PlantStatusReport {
  app::PlantState state = app::PlantState::boot;
  app::FaultCode fault = app::FaultCode::none;
  std::uint32_t rejected_frames = 0;
  std::uint32_t lost_frames = 0;
  std::uint64_t cycle_overruns = 0;
};

/// The plant's real-time pacing: a periodic timer (timerfd on Linux) that says how many periods
/// have elapsed, so that one system call both waits and tells how late the plant is.
class PlantTicker {
 public:
  virtual ~PlantTicker() = default;
  /// Starts the period now; the first wait_next() returns one period later.
  virtual void start(std::int64_t period_ns) = 0;
  /// Blocks until the next period boundary; returns how many boundaries passed since the last
  /// return (1 on schedule, more after a stall: the missed subintervals are then caught up).
  virtual std::uint64_t wait_next() = 0;
  /// The monotonic time of the first boundary (for the log's timestamps).
  virtual std::int64_t origin_ns() const = 0;
};

class PlantIo {
 public:
  virtual ~PlantIo() = default;
  /// Drains every frame received since the last call, non-blocking.
  virtual void drain(PlantInputs& out) = 0;
  /// Blocks until a frame has arrived or `deadline_ns` has passed (lockstep); true if one did.
  virtual bool wait_for_input(std::int64_t deadline_ns) = 0;
  /// Queues the sensor frames of subinterval `subinterval`; they go out at the next flush().
  /// All frames of one subinterval carry the same alive counter, subinterval mod 16, so that
  /// the receiver can tell which readings belong together (docs/PROTOCOL.md).
  virtual void send_sensors(const PlantSensors& sensors, std::uint64_t subinterval) = 0;
  /// Puts every queued frame on the bus (one bus call where the backend can).
  virtual void flush() = 0;
  virtual void send_status(const PlantStatusReport& status) = 0;
};

}  // namespace excavator::plant
