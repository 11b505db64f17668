#include "tools/excavator_trace/message_catalogue.hpp"

#include <tuple>
#include <type_traits>

#include "hal/protocol/excavator_messages.hpp"

namespace excavator::trace {
namespace {

namespace protocol = hal::protocol;

/// Calls visit(i, field) for the payload signal members of `message` in declaration order,
/// which the generator keeps equal to kSignals order. Structured bindings, because C++20 has
/// no other way to reach a member's type by position: the enum members give their value names
/// through the generated to_string(). A message type whose member count differs from
/// kSignalCount does not compile here.
template <typename Message, typename Visit>
void for_each_signal_field(const Message& message, Visit&& visit) {
  constexpr std::size_t kCount = Message::kSignalCount;
  static_assert(kCount <= kMaxSignalsPerMessage, "raise kMaxSignalsPerMessage and add a case below");
  if constexpr (kCount == 1) {
    const auto& [a] = message;
    visit(0, a);
  } else if constexpr (kCount == 2) {
    const auto& [a, b] = message;
    visit(0, a);
    visit(1, b);
  } else if constexpr (kCount == 3) {
    const auto& [a, b, c] = message;
    visit(0, a);
    visit(1, b);
    visit(2, c);
  } else if constexpr (kCount == 4) {
    const auto& [a, b, c, d] = message;
    visit(0, a);
    visit(1, b);
    visit(2, c);
    visit(3, d);
  } else if constexpr (kCount == 5) {
    const auto& [a, b, c, d, e] = message;
    visit(0, a);
    visit(1, b);
    visit(2, c);
    visit(3, d);
    visit(4, e);
  } else if constexpr (kCount == 6) {
    const auto& [a, b, c, d, e, f] = message;
    visit(0, a);
    visit(1, b);
    visit(2, c);
    visit(3, d);
    visit(4, e);
    visit(5, f);
  } else if constexpr (kCount == 7) {
    const auto& [a, b, c, d, e, f, g] = message;
    visit(0, a);
    visit(1, b);
    visit(2, c);
    visit(3, d);
    visit(4, e);
    visit(5, f);
    visit(6, g);
  } else if constexpr (kCount == 8) {
    const auto& [a, b, c, d, e, f, g, h] = message;
    visit(0, a);
    visit(1, b);
    visit(2, c);
    visit(3, d);
    visit(4, e);
    visit(5, f);
    visit(6, g);
    visit(7, h);
  }
}

template <typename Message>
DecodedPayload decode_as(std::span<const std::uint8_t> payload) noexcept {
  const protocol::Unpacked<Message> unpacked = protocol::unpack<Message>(payload);
  DecodedPayload decoded;
  decoded.result = unpacked.result;
  for (std::size_t i = 0; i < Message::kSignalCount; ++i) decoded.physical[i] = get_signal(unpacked.msg, i);
  for_each_signal_field(unpacked.msg, [&decoded](std::size_t i, const auto& field) {
    using Field = std::remove_cvref_t<decltype(field)>;
    if constexpr (std::is_enum_v<Field>) decoded.value_names[i] = to_string(field);
  });
  return decoded;
}

template <typename Message>
constexpr MessageDescriptor describe_message() {
  return MessageDescriptor{Message::kName,      Message::kId,
                           Message::kDlc,       Message::kCycleTime_ms,
                           Message::kE2eDataId, std::span<const protocol::SignalInfo>(Message::kSignals),
                           &decode_as<Message>};
}

template <typename Tuple>
struct Catalogue;
template <typename... Messages>
struct Catalogue<std::tuple<Messages...>> {
  static constexpr std::array<MessageDescriptor, sizeof...(Messages)> kMessages{describe_message<Messages>()...};
};

constexpr const auto& kMessages = Catalogue<protocol::MessageTypes>::kMessages;

}  // namespace

std::span<const MessageDescriptor> dbc_messages() noexcept { return kMessages; }

const MessageDescriptor* find_message(const hal::can::LoggedFrame& frame) noexcept {
  if (frame.type != hal::can::LoggedFrameType::data || frame.extended) return nullptr;
  for (const MessageDescriptor& message : kMessages) {
    if (message.id == frame.id) return &message;
  }
  return nullptr;
}

std::size_t message_index(const MessageDescriptor& message) noexcept {
  return static_cast<std::size_t>(&message - kMessages.data());
}

std::uint32_t dbc_bit_rate_bit_per_s() noexcept { return protocol::kBitRate_bit_per_s; }

}  // namespace excavator::trace
