#include "firmware/program/bus_setup.hpp"

#include <cstdint>
#include <vector>

namespace excavator::program {

hal::can::IdFilter listening_filter(std::span<const hal::link::IdBlock> blocks) {
  std::vector<std::uint16_t> ids;
  for (const hal::link::IdBlock& b : blocks) {
    for (unsigned id = b.first; id <= b.last; ++id) ids.push_back(static_cast<std::uint16_t>(id));
  }
  auto filter = hal::can::IdFilter::only(std::span<const std::uint16_t>(ids));
  if (!filter) throw BusUnavailable("internal error: identifier " + std::to_string(filter.error()) + " out of range");
  return *filter;
}

std::unique_ptr<hal::can::SocketCanBus> open_bus(const std::string& iface, std::span<const hal::link::IdBlock> blocks) {
  auto bus = hal::can::SocketCanBus::open(iface, listening_filter(blocks));
  if (!bus) throw BusUnavailable(bus.error().message);
  return std::make_unique<hal::can::SocketCanBus>(std::move(bus).value());
}

}  // namespace excavator::program
