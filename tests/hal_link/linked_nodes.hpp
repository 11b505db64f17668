#pragma once
/// The controller's and the plant's links on one in-process bus (hal::can::VirtualBus), as
/// excavator-controller and excavator-plant open theirs on vcan0: each endpoint's filter passes
/// the identifier blocks its side listens to (hal/link/protocol_ids.hpp). Both links sit on a
/// FaultInjectingBus (disarmed until a test arms it), and two more nodes share the wire: an
/// injector that sends hand-made frames and a recorder that sees every frame.
///
/// Also the frame builders the tests use: frames packed by the generated codec, and protected
/// frames assembled bit by bit after docs/PROTOCOL.md ("Signal layout", "E2E protection"),
/// independently of the codec.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "hal/can/can_frame.hpp"
#include "hal/can/fault_injecting_bus.hpp"
#include "hal/can/id_filter.hpp"
#include "hal/can/virtual_bus.hpp"
#include "hal/link/controller_link.hpp"
#include "hal/link/plant_link.hpp"
#include "hal/link/protocol_ids.hpp"
#include "hal/protocol/e2e_frame.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "tests/support/fake_loop_clock.hpp"

namespace hal::link::testing {

/// A filter passing every identifier of `blocks`.
inline can::IdFilter filter_for(std::span<const IdBlock> blocks) {
  std::vector<std::uint16_t> ids;
  for (const IdBlock& b : blocks) {
    for (std::uint32_t id = b.first; id <= b.last; ++id) ids.push_back(static_cast<std::uint16_t>(id));
  }
  return can::IdFilter::only(std::span<const std::uint16_t>(ids)).value();
}

inline constexpr std::int64_t kLinkClockStart_ns = 1'000'000'000;
/// Every read of the loop clock moves it on by this much, so that a link waiting for a
/// deadline always reaches it: a test whose expectation fails ends instead of hanging.
inline constexpr std::int64_t kLinkClockStepPerRead_ns = 1'000'000;

struct LinkedNodes {
  LinkedNodes() { clock.set_advance_per_read_ns(kLinkClockStepPerRead_ns); }

  can::VirtualBus bus;  // first: it must outlive every endpoint
  excavator::test_support::FakeLoopClock clock{kLinkClockStart_ns};
  can::VirtualBusEndpoint controller_end{bus, filter_for(kControllerListensTo), 256};
  can::VirtualBusEndpoint plant_end{bus, filter_for(kPlantListensTo), 256};
  can::VirtualBusEndpoint injector{bus, can::IdFilter::none(), 1};
  can::VirtualBusEndpoint recorder{bus, can::IdFilter::all(), 1024};
  can::FaultInjectingBus controller_bus{controller_end};
  can::FaultInjectingBus plant_bus{plant_end};
  ControllerLink controller{controller_bus, clock};
  PlantLink plant{plant_bus, clock};

  /// Puts `frame` on the wire from the injector node.
  void inject(const can::CanFrame& frame) { static_cast<void>(injector.send(frame)); }
  /// Every frame the recorder has seen since the last call.
  std::vector<can::CanFrame> recorded() {
    std::vector<can::CanFrame> frames;
    can::CanFrame f;
    while (recorder.receive(f) == can::ReceiveStatus::frame) frames.push_back(f);
    return frames;
  }
};

/// `msg` packed by the generated codec with alive counter `counter` (`ok` expected).
template <typename Message>
can::CanFrame packed(const Message& msg, std::uint8_t counter) {
  const protocol::PackedFrame p = protocol::pack(msg, counter);
  return can::make_frame(static_cast<std::uint16_t>(p.id), p.payload());
}

/// A frame of `id` whose bytes 1.. are `tail` and whose byte 0 is the E2E CRC over `data_id`.
inline can::CanFrame protected_frame(std::uint16_t id, std::uint16_t data_id,
                                     std::initializer_list<std::uint8_t> tail) {
  std::array<std::uint8_t, 8> bytes{};
  std::size_t n = 1;
  for (const std::uint8_t b : tail) bytes[n++] = b;
  const std::span<const std::uint8_t> payload(bytes.data(), n);
  bytes[0] = protocol::e2e_crc(data_id, payload);
  return can::make_frame(id, payload);
}

/// EncoderBoomArm assembled by hand from raw field values: alive counter in bits 8..11,
/// Theta2 (s18) in bits 12..29, Theta3 (u18) in bits 30..47, Intel order, 6 bytes, CRC over
/// data ID 0x1181 (hal/excavator.dbc).
inline can::CanFrame encoder_boom_arm_by_hand(std::uint8_t counter, std::int32_t raw_theta2, std::uint32_t raw_theta3) {
  const std::uint64_t word = (std::uint64_t{counter} & 0xFU) << 8 |
                             (static_cast<std::uint64_t>(static_cast<std::uint32_t>(raw_theta2)) & 0x3FFFFU) << 12 |
                             (std::uint64_t{raw_theta3} & 0x3FFFFU) << 30;
  return protected_frame(0x181, 0x1181,
                         {static_cast<std::uint8_t>(word >> 8), static_cast<std::uint8_t>(word >> 16),
                          static_cast<std::uint8_t>(word >> 24), static_cast<std::uint8_t>(word >> 32),
                          static_cast<std::uint8_t>(word >> 40)});
}

/// The frame as candump prints its payload, e.g. "AF8F1A06D084".
inline std::string hex(const can::CanFrame& frame) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string text;
  for (const std::uint8_t b : frame.payload()) {
    text.push_back(kDigits[b >> 4]);
    text.push_back(kDigits[b & 0xFU]);
  }
  return text;
}

}  // namespace hal::link::testing
