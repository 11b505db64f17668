#pragma once
/// Opening a node's CAN interface at start-up: a SocketCAN socket whose kernel filter passes
/// exactly the identifier blocks the node listens to (hal/link/protocol_ids.hpp). Start-up
/// code: allocates, throws.
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "hal/can/linux/socket_can_bus.hpp"
#include "hal/link/protocol_ids.hpp"

namespace excavator::program {

/// The interface cannot be opened (no such interface, no CAN in the kernel, no permission).
class BusUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The receive filter of a node listening to `blocks`: every identifier in them. Throws
/// BusUnavailable (an internal error) for a block beyond the 11-bit identifiers.
[[nodiscard]] hal::can::IdFilter listening_filter(std::span<const hal::link::IdBlock> blocks);

/// Opens `iface` listening to `blocks`. Throws BusUnavailable with the backend's message.
[[nodiscard]] std::unique_ptr<hal::can::SocketCanBus> open_bus(const std::string& iface,
                                                               std::span<const hal::link::IdBlock> blocks);

}  // namespace excavator::program
