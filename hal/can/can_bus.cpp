#include "hal/can/can_bus.hpp"

namespace hal::can {

std::string_view to_string(SendStatus status) noexcept {
  switch (status) {
    case SendStatus::ok: return "ok";
    case SendStatus::tx_buffer_full: return "tx_buffer_full";
    case SendStatus::bus_off: return "bus_off";
    case SendStatus::interface_down: return "interface_down";
    case SendStatus::invalid_frame: return "invalid_frame";
    case SendStatus::error: return "error";
  }
  return "unknown";
}

std::string_view to_string(ReceiveStatus status) noexcept {
  switch (status) {
    case ReceiveStatus::frame: return "frame";
    case ReceiveStatus::empty: return "empty";
    case ReceiveStatus::error: return "error";
  }
  return "unknown";
}

std::string_view to_string(WaitStatus status) noexcept {
  switch (status) {
    case WaitStatus::readable: return "readable";
    case WaitStatus::timeout: return "timeout";
    case WaitStatus::error: return "error";
    case WaitStatus::unsupported: return "unsupported";
  }
  return "unknown";
}

}  // namespace hal::can
