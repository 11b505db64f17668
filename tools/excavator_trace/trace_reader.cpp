#include "tools/excavator_trace/trace_reader.hpp"

#include "hal/can/candump_log.hpp"

namespace excavator::trace {

bool TraceReader::next(hal::can::LoggedFrame& frame) {
  while (std::getline(in_, line_)) {
    ++line_number_;
    if (line_.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto parsed = hal::can::parse_candump_log_line(line_);
    if (!parsed) {
      throw TraceInputError(source_ + ":" + std::to_string(line_number_) + ": " + hal::can::describe(parsed.error()));
    }
    frame = *parsed;
    return true;
  }
  if (in_.bad()) throw std::runtime_error("cannot read " + source_);
  return false;
}

}  // namespace excavator::trace
