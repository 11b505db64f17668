#pragma once
/// The two nodes' states and the fault codes, exactly as the bus carries them: the enums are
/// generated from the value tables of hal/excavator.dbc (ControllerStatus.ControllerState,
/// PlantStatus.PlantState, FaultCode), so the firmware, the plant and every decoder share one
/// definition, and `to_string` gives the DBC's names.
///
///   controller: boot → wait_for_plant → hold → dig → done      any fault → safe_hold (latched)
///   plant:      boot (valves closed) → running → locked (valves closed, latched)
///
/// docs/RUNTIME.md lists the reaction to every fault code.
#include "hal/protocol/excavator_messages.hpp"

namespace hal::io {

using protocol::ControllerState;
using protocol::FaultCode;
using protocol::PlantState;
using protocol::to_string;

}  // namespace hal::io
