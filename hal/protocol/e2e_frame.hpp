#pragma once
/// Where the E2E protection sits in a frame and what the CRC covers.
///
/// Every frame on the bus (hal/excavator.dbc) carries, in the style of AUTOSAR E2E profile 1
/// (data-ID mode BOTH, CRC offset 0, counter offset 8):
///   byte 0      CRC-8 SAE J1850 over the 16-bit data ID of the message (low byte, then high
///               byte; never transmitted) and the payload bytes 1 .. DLC-1;
///   bits 8..11  4-bit alive counter, incremented by one per transmitted frame, 15 wraps to 0.
/// Deviation from profile 1/11, on purpose: the counter uses all 16 values (profile 1 stops at
/// 14 and reserves 15). Our senders have no "invalid data" frame to mark with 15: a sender
/// without valid data stays silent and reports its state in its status frame.
///
/// The CRC follows the profile 1 call sequence of AUTOSAR Crc_CalculateCRC8:
///   crc = Crc8(&id_low, 1, 0xFF); crc = Crc8(&id_high, 1, crc); crc = Crc8(&data[1], n-1, crc);
///   crc ^= 0xFF
/// The start value 0xFF cancels the routine's own init XOR and the last XOR cancels its final
/// XOR, so the net register starts at 0x00 and has no final XOR (it equals CRC-8/GSM-A over
/// id_low, id_high, data[1..n)). It therefore differs from the plain crc8_sae_j1850() of the
/// same bytes; tests/hal_protocol pins both with hand-computed values.
#include <cstddef>
#include <cstdint>
#include <span>

namespace hal::protocol {

inline constexpr std::size_t kE2eCrcByte = 0;
inline constexpr std::size_t kE2eCounterByte = 1;
inline constexpr std::uint8_t kE2eCounterMask = 0x0FU;
/// Number of distinct alive-counter values (0..15).
inline constexpr std::uint8_t kE2eCounterModulo = 16U;
/// Smallest protected payload: CRC byte plus counter byte.
inline constexpr std::size_t kE2eMinimumDlc = 2;

/// CRC byte of an E2E-protected payload (the whole payload, DLC bytes, byte 0 included: its
/// current content is ignored). An empty payload gives the CRC over the data ID alone.
/// Complexity O(DLC); no allocation; cannot fail.
[[nodiscard]] std::uint8_t e2e_crc(std::uint16_t data_id, std::span<const std::uint8_t> payload) noexcept;

/// Alive counter of a payload (low nibble of byte 1); 0 for a payload shorter than 2 bytes.
[[nodiscard]] constexpr std::uint8_t e2e_counter(std::span<const std::uint8_t> payload) noexcept {
  return payload.size() > kE2eCounterByte ? static_cast<std::uint8_t>(payload[kE2eCounterByte] & kE2eCounterMask)
                                          : std::uint8_t{0};
}

/// The counter a sender uses for its next frame: (counter + 1) mod 16.
[[nodiscard]] constexpr std::uint8_t e2e_next_counter(std::uint8_t counter) noexcept {
  return static_cast<std::uint8_t>((counter + 1U) & kE2eCounterMask);
}

}  // namespace hal::protocol
