#pragma once
/// The controller's state machine and fault codes, with the numeric values the bus carries
/// (hal/excavator.dbc, ControllerStatus and PlantStatus value tables; a test keeps them equal).
///
///   boot → wait_for_plant → hold → dig → done        any fault → safe_hold (latched)
///
/// safe_hold: the controller stops commanding the cylinders and keeps reporting its status;
/// without commands the plant's load-holding valves close within its command timeout
/// (docs/RUNTIME.md lists the reaction to every fault).
#include <cstdint>

namespace excavator::app {

enum class ControllerState : std::uint8_t { boot = 0, wait_for_plant = 1, hold = 2, dig = 3, done = 4, safe_hold = 5 };

enum class PlantState : std::uint8_t { boot = 0, running = 1, locked = 2 };

enum class FaultCode : std::uint8_t {
  none = 0,
  sensor_timeout = 1,       ///< controller: no complete sensor set for runtime.sensor_timeout_subintervals
  command_timeout = 2,      ///< plant: no command for runtime.command_timeout_subintervals
  bad_crc = 3,              ///< reported, not latched: frames are rejected and counted
  bad_counter = 4,          ///< reported, not latched: stale or out-of-sequence alive counter
  value_out_of_range = 5,   ///< a protected frame carried a value outside its DBC range or the joint box
  bus_off = 6,              ///< the CAN controller went bus-off
  plant_locked = 7,         ///< the plant closed its load-holding valves while the controller was active
  unreachable_target = 8,   ///< the control law could not produce a command (Γ singular)
  config = 9,               ///< start-up refused the configuration
  deadline_overrun = 10,    ///< reserved: deadline misses are counted, never a fault by themselves
  heartbeat_timeout = 11,   ///< the other side never appeared (start-up) or its status stopped
};

const char* to_string(ControllerState state);
const char* to_string(PlantState state);
const char* to_string(FaultCode fault);

}  // namespace excavator::app
