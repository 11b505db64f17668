#pragma once
/// The plant-simulator process's behaviour on the bus: the ExcavatorPlant stepped in real time
/// (its own clock, 1 kHz) or in lockstep (exactly one subinterval per SYNC frame), commands
/// applied with zero-order hold, sensors published every subinterval, and the load-holding
/// valves closed when commands stop (docs/RUNTIME.md).
///
/// - Starts with the valves closed (PlantState::boot); the first accepted command opens them
///   (running).
/// - Locks (PlantState::locked, status sent at once) when no command arrived for
///   runtime.command_timeout_subintervals of its subintervals (in real time: of its
///   on-schedule subintervals; steps caught up back to back after a stall do not count), when in lockstep nothing arrived
///   for runtime.lockstep_command_timeout_s of wall time, or at once when the controller reports
///   safe_hold (the controller's fault is then the lock's reason, e.g. sensor_timeout). A lock is latched until the process restarts, like a machine whose valves need
///   an operator reset.
/// - Locks at once, with no fault, when the controller reports `finished` (the hand-over at the
///   end of a dig), sends that subinterval's frames with its locked status and ends.
/// - Otherwise ends after it has been locked for `exit_after_lock_ns`, or on request (SIGTERM,
///   SIGINT: locks with stop_requested and reports it before it ends).
///
/// - As a test rig, plays the sensor faults of `settings.sensor_faults` (none by default).
///
/// No allocation in the loop; all I/O through PlantIo and hal::io::LoopClock.
#include <csignal>
#include <cstdint>

#include "firmware/app/loop_statistics.hpp"
#include "hal/io/loop_clock.hpp"
#include "hal/io/plant_io.hpp"
#include "hal/io/plant_ticker.hpp"
#include "plant_sim/plant_log.hpp"
#include "plant_sim/sensor_faults.hpp"

namespace excavator::plant {

using hal::io::PlantInputs;
using hal::io::PlantIo;
using hal::io::PlantStatusReport;
using hal::io::PlantTicker;

enum class PlantMode { realtime, lockstep };

struct PlantNodeSettings {
  PlantMode mode = PlantMode::realtime;
  std::int64_t subinterval_ns = 0;
  int command_timeout_subintervals = 0;
  std::int64_t lockstep_command_timeout_ns = 0;
  int status_period_subintervals = 0;
  std::int64_t exit_after_lock_ns = 0;
  std::uint64_t max_steps = 0;  ///< safety net: the plant stops after this many subintervals
  SensorFaults sensor_faults;   ///< none by default (sensor_faults.hpp)
};

enum class PlantExit {
  dig_complete,  ///< locked on the controller's hand-over (`finished`), or after its last status said done
  command_loss,  ///< locked because commands stopped (or the controller reported safe_hold)
  max_steps,
  stopped,  ///< asked to stop (signal)
};

const char* to_string(PlantExit exit);

struct PlantRunReport {
  PlantExit exit = PlantExit::stopped;
  hal::io::FaultCode lock_reason = hal::io::FaultCode::none;
  std::uint64_t lock_step = 0;          ///< subinterval at which the valves closed
  int quiet_subintervals_at_lock = 0;   ///< on-schedule subintervals without a command then
  std::uint64_t last_command_step = 0;  ///< subinterval of the last accepted command
  /// ... and its time on the loop clock; -1 where it was not read (lockstep reads the clock
  /// only after a silence and while locked, not per SYNC burst).
  std::int64_t last_command_ns = 0;
  std::int64_t lock_ns = 0;  ///< time of the lock on the loop clock
  std::uint64_t duplicate_syncs = 0;
  std::uint64_t skipped_syncs = 0;  ///< SYNC ticks that jumped ahead (steps caught up)
  app::LoopStatistics loop;
  PlantInputs last_inputs;
};

class PlantNode {
 public:
  /// `ticker` paces the real-time mode (unused in lockstep).
  PlantNode(ExcavatorPlant& plant, PlantIo& io, PlantLog& log, hal::io::LoopClock& clock, PlantTicker& ticker,
            const PlantNodeSettings& settings);

  /// Runs until the plant has been locked long enough, max_steps, or *stop becomes non-zero.
  PlantRunReport run(const volatile std::sig_atomic_t* stop);

 private:
  void handle(const PlantInputs& in, std::int64_t now_ns);
  void lock(hal::io::FaultCode reason, std::int64_t now_ns);
  void publish(std::int64_t now_ns, bool log_it);
  void maybe_send_status(bool force);
  bool should_exit(std::int64_t now_ns) const;
  /// steps × subinterval: the time the plant has simulated.
  std::int64_t machine_time_ns() const;
  PlantRunReport run_realtime(const volatile std::sig_atomic_t* stop);
  PlantRunReport run_lockstep(const volatile std::sig_atomic_t* stop);

  ExcavatorPlant& plant_;
  PlantIo& io_;
  PlantLog& log_;
  hal::io::LoopClock& clock_;
  PlantTicker& ticker_;
  PlantNodeSettings settings_;
  hal::io::PlantState state_ = hal::io::PlantState::boot;
  bool status_due_ = true;
  std::uint64_t last_status_step_ = 0;
  bool ever_commanded_ = false;
  std::uint64_t first_command_step_ = 0;                                  // the origin of the sensor faults' schedule
  hal::io::JointVector frozen_theta_rad_ = hal::io::JointVector::Zero();  // a frozen encoder's angles
  bool encoders_frozen_ = false;
  bool handed_over_ = false;    // locked on the controller's `finished`: the run ends
  int quiet_subintervals_ = 0;  // real time: on-schedule subintervals since the last command
  PlantRunReport report_;
};

}  // namespace excavator::plant
