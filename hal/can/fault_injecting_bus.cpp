#include "hal/can/fault_injecting_bus.hpp"

namespace hal::can {

bool FaultInjectingBus::Corruption::apply(CanFrame& frame) noexcept {
  if (remaining == 0 || byte_index >= frame.dlc) return false;
  frame.data[byte_index] = static_cast<std::uint8_t>(frame.data[byte_index] ^ xor_mask);
  --remaining;
  return true;
}

void FaultInjectingBus::corrupt_next_sent(std::size_t byte_index, std::uint8_t xor_mask, std::uint32_t count) noexcept {
  sent_corruption_ = Corruption{byte_index, xor_mask, count};
}

void FaultInjectingBus::corrupt_next_received(std::size_t byte_index, std::uint8_t xor_mask,
                                              std::uint32_t count) noexcept {
  received_corruption_ = Corruption{byte_index, xor_mask, count};
}

void FaultInjectingBus::fail_next_sends(std::uint32_t count, SendStatus status) noexcept {
  sends_to_fail_ = count;
  failed_send_status_ = status;
}

SendStatus FaultInjectingBus::send(const CanFrame& frame) noexcept {
  if (sends_to_fail_ > 0) {
    --sends_to_fail_;
    ++injected_.sends_failed;
    return failed_send_status_;
  }
  if (sent_to_drop_ > 0 && frame.is_valid()) {
    --sent_to_drop_;
    ++injected_.sent_dropped;
    return SendStatus::ok;
  }
  CanFrame outgoing = frame;
  if (sent_corruption_.apply(outgoing)) ++injected_.sent_corrupted;
  return inner_.send(outgoing);
}

ReceiveStatus FaultInjectingBus::receive(CanFrame& frame) noexcept {
  for (;;) {
    CanFrame incoming;
    const ReceiveStatus status = inner_.receive(incoming);
    if (status != ReceiveStatus::frame) return status;
    if (received_to_drop_ > 0) {
      --received_to_drop_;
      ++injected_.received_dropped;
      continue;
    }
    if (received_corruption_.apply(incoming)) ++injected_.received_corrupted;
    frame = incoming;
    return ReceiveStatus::frame;
  }
}

BusHealth FaultInjectingBus::health() const noexcept {
  BusHealth health = inner_.health();
  health.frames_sent += injected_.sent_dropped;
  health.tx_dropped += injected_.sends_failed;
  health.frames_received -= injected_.received_dropped;
  return health;
}

}  // namespace hal::can
