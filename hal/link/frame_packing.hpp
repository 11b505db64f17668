#pragma once
/// The send side shared by both links: a message packed with the sender's next alive counter
/// into a CAN frame, under the protocol's encode policy (a value the DBC cannot carry means
/// the frame is not sent, and is counted), and the mapping between the HAL's physical types
/// and the generated message structs.
#include <cstdint>

#include "hal/can/can_bus.hpp"
#include "hal/io/joint_space.hpp"
#include "hal/io/node_state.hpp"
#include "hal/io/sensor_reading.hpp"
#include "hal/protocol/excavator_messages.hpp"

namespace hal::link {

struct SendCounters {
  std::uint64_t sent = 0;
  std::uint64_t unencodable = 0;  ///< not sent: a value the DBC cannot carry
  std::uint64_t bus_refused = 0;  ///< not sent: the bus refused (tx buffer full, bus-off, …)
};

/// Packs `msg` with alive counter `counter` into `frame`. On success advances `counter` and
/// returns true; otherwise counts the frame as not encodable and leaves both unchanged.
template <typename Message>
bool pack_frame(const Message& msg, std::uint8_t& counter, can::CanFrame& frame, SendCounters& counters) {
  const protocol::PackedFrame packed = protocol::pack(msg, counter);
  if (!packed.result.ok()) {
    ++counters.unencodable;
    return false;
  }
  counter = protocol::e2e_next_counter(counter);
  frame = can::make_frame(static_cast<std::uint16_t>(packed.id), packed.payload());
  return true;
}

/// The three sensor messages of one subinterval.
struct SensorMessages {
  protocol::EncoderBoomArm boom_arm;
  protocol::EncoderBucket bucket;
  protocol::BucketForce force;
};
SensorMessages to_messages(const hal::io::SensorReading& sensors);
protocol::CylinderCommand to_message(const io::CylinderForces& command_N);
io::CylinderForces from_message(const protocol::CylinderCommand& msg);

/// A status frame's saturating 16- and 8-bit counters.
std::uint16_t saturate_u16(std::uint64_t value);
std::uint8_t saturate_u8(std::uint64_t value);

}  // namespace hal::link
