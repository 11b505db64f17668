#include "hal/link/frame_send_queue.hpp"

namespace hal::link {

void FrameSendQueue::flush(can::CanBus& bus, SendCounters& counters) {
  if (queued_ == 0) return;
  const std::size_t sent = bus.send_many(std::span<const can::CanFrame>(frames_.data(), queued_));
  counters.sent += sent;
  counters.bus_refused += queued_ - sent;
  queued_ = 0;
}

}  // namespace hal::link
