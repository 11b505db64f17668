#include "hal/can/bus_health.hpp"

namespace hal::can {

void record_error_frame(const CanErrorFrame& frame, BusHealth& health) noexcept {
  ErrorFrameCounts& counts = health.error_frames;
  ++counts.total;
  const auto has = [&frame](std::uint32_t error_class) { return (frame.classes & error_class) != 0U; };
  if (has(error_class::kTxTimeout)) ++counts.tx_timeout;
  if (has(error_class::kLostArbitration)) ++counts.lost_arbitration;
  if (has(error_class::kProtocol)) ++counts.protocol_violation;
  if (has(error_class::kTransceiver)) ++counts.transceiver;
  if (has(error_class::kNoAck)) ++counts.no_ack;
  if (has(error_class::kBusError)) ++counts.bus_error;
  if (has(error_class::kController)) {
    ++counts.controller_problem;
    const std::uint8_t status = frame.data[kControllerStatusByte];
    if ((status & (controller_status::kRxPassive | controller_status::kTxPassive)) != 0U) {
      ++counts.error_passive;
      health.error_passive = true;
    }
    if ((status & controller_status::kBackToActive) != 0U) {
      health.error_passive = false;
      health.bus_off = false;
    }
  }
  // Restart before bus-off: a frame that carries both is read as bus-off, the safer reading.
  if (has(error_class::kRestarted)) {
    ++counts.restarted;
    health.bus_off = false;
    health.error_passive = false;
  }
  if (has(error_class::kBusOff)) {
    ++counts.bus_off;
    health.bus_off = true;
  }
  if (has(error_class::kErrorCounters)) {
    health.tx_error_counter = frame.data[kTxErrorCounterByte];
    health.rx_error_counter = frame.data[kRxErrorCounterByte];
  }
}

void record_data_frame_received(BusHealth& health) noexcept {
  ++health.frames_received;
  // Only bus-off is disproved: an error-passive controller still receives.
  health.bus_off = false;
}

}  // namespace hal::can
