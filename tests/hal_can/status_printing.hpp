#pragma once
/// GoogleTest printers for the bus layer's status enums, so that a failed expectation reads
/// "tx_buffer_full" instead of "1-byte object <01>".
#include <ostream>

#include "hal/can/can_bus.hpp"

namespace hal::can {

inline void PrintTo(SendStatus status, std::ostream* out) { *out << to_string(status); }
inline void PrintTo(ReceiveStatus status, std::ostream* out) { *out << to_string(status); }
inline void PrintTo(WaitStatus status, std::ostream* out) { *out << to_string(status); }

}  // namespace hal::can
