#include "firmware/app/controller_state.hpp"

namespace excavator::app {

const char* to_string(ControllerState state) {
  switch (state) {
    case ControllerState::boot: return "boot";
    case ControllerState::wait_for_plant: return "wait_for_plant";
    case ControllerState::hold: return "hold";
    case ControllerState::dig: return "dig";
    case ControllerState::done: return "done";
    case ControllerState::safe_hold: return "safe_hold";
  }
  return "unknown";
}

const char* to_string(PlantState state) {
  switch (state) {
    case PlantState::boot: return "boot";
    case PlantState::running: return "running";
    case PlantState::locked: return "locked";
  }
  return "unknown";
}

const char* to_string(FaultCode fault) {
  switch (fault) {
    case FaultCode::none: return "none";
    case FaultCode::sensor_timeout: return "sensor_timeout";
    case FaultCode::command_timeout: return "command_timeout";
    case FaultCode::bad_crc: return "bad_crc";
    case FaultCode::bad_counter: return "bad_counter";
    case FaultCode::value_out_of_range: return "value_out_of_range";
    case FaultCode::bus_off: return "bus_off";
    case FaultCode::plant_locked: return "plant_locked";
    case FaultCode::unreachable_target: return "unreachable_target";
    case FaultCode::config: return "config";
    case FaultCode::deadline_overrun: return "deadline_overrun";
    case FaultCode::heartbeat_timeout: return "heartbeat_timeout";
  }
  return "unknown";
}

}  // namespace excavator::app
