// hal/protocol/crc8_sae_j1850.cpp: table-driven CRC-8 SAE J1850 (table built at compile time).
#include "hal/protocol/crc8_sae_j1850.hpp"

#include <array>
#include <cstddef>

namespace hal::protocol {
namespace {

// Non-reflected CRC: the register's top bit is the next one to leave, so each table entry is
// the register after shifting one input byte through the polynomial division, bit by bit.
constexpr std::array<std::uint8_t, 256> make_table() noexcept {
  std::array<std::uint8_t, 256> table{};
  for (std::size_t byte = 0; byte < table.size(); ++byte) {
    auto reg = static_cast<std::uint8_t>(byte);
    for (int bit = 0; bit < 8; ++bit) {
      const bool top = (reg & 0x80U) != 0U;
      reg = static_cast<std::uint8_t>(reg << 1U);
      if (top) {
        reg = static_cast<std::uint8_t>(reg ^ kCrc8SaeJ1850Polynomial);
      }
    }
    table[byte] = reg;
  }
  return table;
}

constexpr std::array<std::uint8_t, 256> kTable = make_table();

// Feeds `data` through the raw register (no init, no final XOR).
constexpr std::uint8_t update_register(std::uint8_t reg, std::span<const std::uint8_t> data) noexcept {
  for (const std::uint8_t byte : data) {
    reg = kTable[static_cast<std::uint8_t>(reg ^ byte)];
  }
  return reg;
}

static_assert(kTable[1] == kCrc8SaeJ1850Polynomial, "table entry 1 is the polynomial itself");

}  // namespace

std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> data) noexcept {
  return static_cast<std::uint8_t>(update_register(kCrc8SaeJ1850Init, data) ^ kCrc8SaeJ1850XorOut);
}

std::uint8_t crc8_sae_j1850_continue(std::uint8_t previous, std::span<const std::uint8_t> data) noexcept {
  // Undo the previous final XOR to recover the register, continue, re-apply the XOR.
  const auto reg = static_cast<std::uint8_t>(previous ^ kCrc8SaeJ1850XorOut);
  return static_cast<std::uint8_t>(update_register(reg, data) ^ kCrc8SaeJ1850XorOut);
}

}  // namespace hal::protocol
