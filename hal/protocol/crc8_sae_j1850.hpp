#pragma once
/// CRC-8 SAE J1850, the checksum of every bus frame.
///
/// Parameters (Rocksoft model): width 8, polynomial 0x1D, init 0xFF, no reflection, final XOR 0xFF;
/// check value over ASCII "123456789" = 0x4B. Same algorithm as AUTOSAR's Crc_CalculateCRC8.
/// The E2E convention (data ID, start value) built on it is in e2e_frame.hpp.
#include <cstdint>
#include <span>

namespace hal::protocol {

inline constexpr std::uint8_t kCrc8SaeJ1850Polynomial = 0x1DU;
inline constexpr std::uint8_t kCrc8SaeJ1850Init = 0xFFU;
inline constexpr std::uint8_t kCrc8SaeJ1850XorOut = 0xFFU;
/// CRC of ASCII "123456789".
inline constexpr std::uint8_t kCrc8SaeJ1850Check = 0x4BU;

/// Standard CRC-8 SAE J1850 of `data` (init 0xFF, final XOR 0xFF). An empty span gives 0x00.
/// Complexity O(n), one 256-byte constant table lookup per byte; no allocation; cannot fail.
[[nodiscard]] std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> data) noexcept;

/// Continues a CRC in the convention of AUTOSAR Crc_CalculateCRC8(data, len, start, false):
/// `previous` is the result of the previous call over the preceding bytes; the returned value
/// has the final XOR applied again. So crc8_sae_j1850_continue(crc8_sae_j1850(a), b) ==
/// crc8_sae_j1850(a ++ b), and crc8_sae_j1850_continue(0x00, a) == crc8_sae_j1850(a) (0x00 is
/// the CRC of no bytes). Complexity O(n); no allocation; cannot fail.
[[nodiscard]] std::uint8_t crc8_sae_j1850_continue(std::uint8_t previous, std::span<const std::uint8_t> data) noexcept;

}  // namespace hal::protocol
