#pragma once
/// The messages of hal/excavator.dbc as data, for
/// a tool that meets them at run time: name, identifier, DLC, cycle time, E2E data ID, signal
/// descriptions, and a decoder into physical values. Built at compile time from the generated
/// codec (hal/protocol/excavator_messages.hpp: MessageTypes, kSignals, unpack, get_signal), so it
/// follows the DBC without a parser of its own.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "hal/can/logged_frame.hpp"
#include "hal/protocol/codec_result.hpp"

namespace excavator::trace {

/// Most payload signals one message has (checked against the DBC at compile time).
inline constexpr std::size_t kMaxSignalsPerMessage = 8;

/// One payload decoded by the generated unpack().
struct DecodedPayload {
  /// ok, out_of_range (signal_mask says which) or wrong_length (nothing decoded).
  hal::protocol::CodecResult result{};
  /// Physical value of each signal, in kSignals order (an enum signal: its raw value).
  std::array<double, kMaxSignalsPerMessage> physical{};
  /// An enum signal's DBC value name ("unlisted" for a value without one); empty for others.
  std::array<std::string_view, kMaxSignalsPerMessage> value_names{};
};

struct MessageDescriptor {
  std::string_view name;
  std::uint32_t id = 0;
  std::size_t dlc = 0;
  std::uint32_t cycle_time_ms = 0;
  std::uint16_t e2e_data_id = 0;
  std::span<const hal::protocol::SignalInfo> signals;
  /// unpack<Message>(payload) with every value made physical. O(DLC); no allocation.
  DecodedPayload (*decode)(std::span<const std::uint8_t> payload) noexcept = nullptr;
};

/// Every message of the DBC, in DBC order. O(1).
[[nodiscard]] std::span<const MessageDescriptor> dbc_messages() noexcept;

/// The DBC message `frame` carries: only a classical data frame with an 11-bit identifier
/// of the DBC is one; nullptr for every other frame (foreign). O(number of messages).
[[nodiscard]] const MessageDescriptor* find_message(const hal::can::LoggedFrame& frame) noexcept;

/// Position of `message` in dbc_messages(). O(1).
[[nodiscard]] std::size_t message_index(const MessageDescriptor& message) noexcept;

/// The bus's bit rate from the DBC ("Baudrate"), in bit/s.
[[nodiscard]] std::uint32_t dbc_bit_rate_bit_per_s() noexcept;

}  // namespace excavator::trace
