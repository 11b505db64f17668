#include "tests/support/port_trace.hpp"

namespace excavator::test_support {

std::string_view to_string(PortCall call) {
  switch (call) {
    case PortCall::sleep_until: return "sleep_until";
    case PortCall::yield: return "yield";
    case PortCall::read_sensors: return "read_sensors";
    case PortCall::read_sensor_set: return "read_next_sensor_set";
    case PortCall::send_command: return "send_command";
    case PortCall::send_syncs: return "send_syncs";
    case PortCall::send_status: return "send_status";
    case PortCall::plant_drain: return "plant drain";
    case PortCall::plant_wait_for_input: return "plant wait_for_input";
    case PortCall::plant_send_sensors: return "plant send_sensors";
    case PortCall::plant_flush: return "plant flush";
    case PortCall::plant_send_status: return "plant send_status";
    case PortCall::ticker_wait_next: return "ticker wait_next";
  }
  return "unknown";
}

std::size_t PortTrace::count(PortCall call) const {
  std::size_t n = 0;
  for (const TraceEntry& e : entries_) {
    if (e.call == call) ++n;
  }
  return n;
}

std::vector<std::size_t> PortTrace::positions(PortCall call) const {
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].call == call) at.push_back(i);
  }
  return at;
}

}  // namespace excavator::test_support
