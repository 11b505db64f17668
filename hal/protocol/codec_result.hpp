#pragma once
/// What a generated pack()/unpack() hands back.
///
/// The generated codec (hal/protocol/excavator_messages.hpp, built from hal/excavator.dbc) returns
/// these types; they are hand-written here once so that generic code (the HAL, tools, tests) can
/// use them without knowing the DBC. Plain aggregates: no allocation, nothing that throws.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>

namespace hal::protocol {

/// Outcome for one signal of a pack() or unpack() call.
enum class SignalStatus : std::uint8_t {
  ok = 0,
  saturated = 1,     ///< pack: beyond the DBC [min|max]; clamped to the limit.
  invalid = 2,       ///< pack: NaN, or an enum value without VAL_ entry; placeholder written.
  out_of_range = 3,  ///< unpack: the raw value lies outside [min|max] or has no VAL_ entry.
};

/// Outcome of a whole pack() or unpack() call; ordered by severity (the worst signal wins).
enum class CodecStatus : std::uint8_t {
  ok = 0,
  saturated = 1,     ///< pack: a value was clamped to its DBC limit. Well-formed; do NOT send.
  invalid = 2,       ///< pack: a value had no encoding (NaN, unlisted enum). Do NOT send.
  out_of_range = 3,  ///< unpack: a received value lies outside its DBC limits: a fault.
  wrong_length = 4,  ///< unpack: payload length differs from the DLC; nothing decoded.
};

/// Short stable name ("ok", "saturated", ...), for logs and summaries. O(1).
[[nodiscard]] constexpr std::string_view to_string(CodecStatus status) noexcept {
  switch (status) {
    case CodecStatus::ok: return "ok";
    case CodecStatus::saturated: return "saturated";
    case CodecStatus::invalid: return "invalid";
    case CodecStatus::out_of_range: return "out_of_range";
    case CodecStatus::wrong_length: return "wrong_length";
  }
  return "unknown";
}

/// A status plus which signals caused it.
struct CodecResult {
  CodecStatus status = CodecStatus::ok;
  /// Bit i set: payload signal i (index into the message's kSignals) did not come out ok.
  std::uint64_t signal_mask = 0;

  [[nodiscard]] constexpr bool ok() const noexcept { return status == CodecStatus::ok; }

  /// Records the outcome of signal `index` (< 64); keeps the most severe status. O(1).
  constexpr void note(SignalStatus signal_status, unsigned index) noexcept {
    if (signal_status == SignalStatus::ok || index >= 64U) {
      return;
    }
    signal_mask |= std::uint64_t{1} << index;
    const auto as_codec = static_cast<CodecStatus>(signal_status);
    if (static_cast<std::uint8_t>(as_codec) > static_cast<std::uint8_t>(status)) {
      status = as_codec;
    }
  }
};

/// Compile-time description of one payload signal, as written in the DBC. For tools, logs and
/// the conformance test (which checks it against its own reading of the DBC).
struct SignalInfo {
  std::string_view name;  ///< DBC signal name.
  std::string_view unit;  ///< DBC unit string ("" if none).
  unsigned start_bit;     ///< DBC start bit (Intel: LSB position; Motorola: MSB position).
  unsigned length;        ///< Field length in bits, 1..64.
  bool little_endian;     ///< true for Intel ("@1"), false for Motorola ("@0").
  bool is_signed;         ///< true for "-" (two's complement raw value).
  double scale;           ///< physical = raw * scale + offset.
  double offset;
  /// DBC [min|max] (for [0|0] the whole field). pack and unpack decide on the raw value
  /// (round((physical - offset) / scale) against the raw limits), not on these doubles.
  double minimum;
  double maximum;
};

/// One E2E-protected CAN frame as a generated pack() produces it.
struct PackedFrame {
  std::uint32_t id = 0;  ///< 11-bit CAN identifier (the message's kId).
  std::uint8_t dlc = 0;  ///< Bytes to transmit (the message's kDlc).
  /// Frame bytes: data[0] = E2E CRC, low nibble of data[1] = alive counter, then the signals;
  /// unused bits and data[dlc..7] are 0.
  std::array<std::uint8_t, 8> data{};
  /// ok: send it. Anything else: the frame is well-formed (valid CRC) but carries a clamped or
  /// placeholder value; the protocol's rule is that such a frame is NOT sent (docs/PROTOCOL.md,
  /// "Encode policy").
  CodecResult result{};

  /// The `dlc` bytes to put on the bus. O(1).
  [[nodiscard]] std::span<const std::uint8_t> payload() const noexcept { return {data.data(), dlc}; }
};

/// What a generated unpack<Message>() hands back.
template <typename Message>
struct Unpacked {
  /// ok, out_of_range (values are decoded for diagnostics but must not be used: a fault) or
  /// wrong_length (`msg` is default-constructed).
  CodecResult result{};
  Message msg{};

  [[nodiscard]] constexpr bool ok() const noexcept { return result.ok(); }
};

/// Decodes one `Message` payload: unpack<CylinderCommand>(bytes). Range-checks every value;
/// the E2E CRC and alive counter are checked by an E2eReceiver (e2e_receiver.hpp), or by
/// MessageReceiver (message_receiver.hpp), which does both. The work is done by the generated
/// overload unpack_payload(std::type_identity<Message>, payload), found by argument-dependent
/// lookup in the message's namespace, so a codec generated into any namespace plugs in here.
template <typename Message>
[[nodiscard]] Unpacked<Message> unpack(std::span<const std::uint8_t> payload) noexcept {
  return unpack_payload(std::type_identity<Message>{}, payload);
}

}  // namespace hal::protocol
