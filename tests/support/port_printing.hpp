#pragma once
/// GoogleTest printers for the node states, fault codes and set outcomes, so that a failed
/// expectation reads "safe_hold" instead of "1-byte object <05>".
#include <ostream>

#include "hal/io/controller_io.hpp"
#include "hal/io/node_state.hpp"

namespace hal::protocol {

inline void PrintTo(ControllerState state, std::ostream* out) { *out << to_string(state); }
inline void PrintTo(PlantState state, std::ostream* out) { *out << to_string(state); }
inline void PrintTo(FaultCode fault, std::ostream* out) { *out << to_string(fault); }

}  // namespace hal::protocol

namespace hal::io {

inline void PrintTo(SensorSetStatus status, std::ostream* out) {
  switch (status) {
    case SensorSetStatus::complete: *out << "complete"; return;
    case SensorSetStatus::skipped: *out << "skipped"; return;
    case SensorSetStatus::timeout: *out << "timeout"; return;
  }
  *out << "unknown";
}

}  // namespace hal::io
