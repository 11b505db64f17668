// hal/protocol/excavator_messages_invariants.cpp: compiles the generated codec header with the
// project's warning flags (so a generator change that emits a warning breaks the library
// build, on every target) and proves at compile time what the HAL and the firmware rely on.
// It defines nothing.
#include <cstddef>
#include <cstdint>
#include <tuple>

#include "hal/protocol/e2e_frame.hpp"
#include "hal/protocol/e2e_receiver.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "hal/protocol/message_receiver.hpp"

namespace hal::protocol {
namespace {

template <typename Message>
constexpr bool message_is_well_formed() {
  // 11-bit identifier, classical CAN DLC with room for the E2E header.
  static_assert(Message::kId <= 0x7FFU);
  static_assert(Message::kDlc >= kE2eMinimumDlc && Message::kDlc <= 8U);
  static_assert(Message::kCycleTime_ms > 0U);
  // The data ID carries the protocol major version in its top nibble (a peer built from
  // another major version fails every CRC) and the CAN ID below it.
  static_assert(Message::kE2eDataId == ((kProtocolMajorVersion << 12U) | Message::kId));
  static_assert(is_valid(E2eReceiverConfig{Message::kE2eDataId, Message::kDlc, 1U, 0U}));
  static_assert(GeneratedMessage<Message>);
  return true;
}

template <typename... Messages>
constexpr bool all_well_formed(std::tuple<Messages...>* /*unused*/) {
  return (message_is_well_formed<Messages>() && ...);
}

constexpr bool ids_are_distinct() {
  for (std::size_t i = 0; i < kMessageIds.size(); ++i) {
    for (std::size_t j = i + 1U; j < kMessageIds.size(); ++j) {
      if (kMessageIds[i] == kMessageIds[j]) {
        return false;
      }
    }
  }
  return true;
}

static_assert(all_well_formed(static_cast<MessageTypes*>(nullptr)));
static_assert(ids_are_distinct());
static_assert(!is_known_id(0x7FFU), "0x7FF is no message of the protocol");
static_assert(kBitRate_bit_per_s == 1'000'000U, "the bus-load budget in docs/PROTOCOL.md assumes 1 Mbit/s");

// The firmware's watchdog needs three sensor messages per subinterval and the command per
// sample (docs/RUNTIME.md, faults); a DBC edit that changes these cycle times must revisit docs/PROTOCOL.md.
static_assert(EncoderBoomArm::kCycleTime_ms == 1U && EncoderBucket::kCycleTime_ms == 1U &&
              BucketForce::kCycleTime_ms == 1U);
static_assert(CylinderCommand::kCycleTime_ms == 10U);
static_assert(Sync::kLockstepOnly && !CylinderCommand::kLockstepOnly);

}  // namespace
}  // namespace hal::protocol
