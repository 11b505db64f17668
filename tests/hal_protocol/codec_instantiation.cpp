// Instantiates every generated pack()/unpack() and a MessageReceiver per message, so that the
// cross-compile tests (hal_protocol_compiles_for_*) see the whole codec as the firmware uses it
// and not only its declarations. Not linked into anything.
#include <cstddef>
#include <cstdint>
#include <span>
#include <tuple>

#include "hal/protocol/excavator_messages.hpp"
#include "hal/protocol/message_receiver.hpp"

namespace {

template <typename Message>
std::uint32_t round_trip(std::span<const std::uint8_t> bytes, std::uint64_t now_ticks) {
  hal::protocol::MessageReceiver<Message> receiver(1, 3);
  const auto received = receiver.receive(bytes, now_ticks);
  const hal::protocol::PackedFrame packed = pack(received.msg, 0);
  const auto decoded = hal::protocol::unpack<Message>(packed.payload());
  return (received.usable() ? 1U : 0U) + (decoded.ok() ? 2U : 0U) + (receiver.timed_out(now_ticks) ? 4U : 0U);
}

}  // namespace

std::uint32_t protocol_codec_instantiation(std::span<const std::uint8_t> bytes, std::uint64_t now_ticks);

std::uint32_t protocol_codec_instantiation(std::span<const std::uint8_t> bytes, std::uint64_t now_ticks) {
  return std::apply([&](auto... message) { return (round_trip<decltype(message)>(bytes, now_ticks) + ...); },
                    hal::protocol::MessageTypes{});
}
