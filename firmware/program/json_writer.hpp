#pragma once
/// JSON text for the programs' result files. Off the control path (allocates).
#include <string>

namespace excavator::program {

/// Shortest text that reads back to the same double (std::to_chars), "null" for non-finite.
std::string json_number(double value);

}  // namespace excavator::program
