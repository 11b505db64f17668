// hal/protocol/e2e_frame.cpp: the E2E CRC, written as the AUTOSAR profile 1 call sequence so
// that the convention can be read off against the specification line by line.
#include "hal/protocol/e2e_frame.hpp"

#include <array>

#include "hal/protocol/crc8_sae_j1850.hpp"

namespace hal::protocol {

std::uint8_t e2e_crc(std::uint16_t data_id, std::span<const std::uint8_t> payload) noexcept {
  const std::array<std::uint8_t, 1> id_low{static_cast<std::uint8_t>(data_id & 0xFFU)};
  const std::array<std::uint8_t, 1> id_high{static_cast<std::uint8_t>(data_id >> 8U)};
  std::uint8_t crc = crc8_sae_j1850_continue(0xFFU, id_low);
  crc = crc8_sae_j1850_continue(crc, id_high);
  if (payload.size() > kE2eCrcByte + 1U) {
    crc = crc8_sae_j1850_continue(crc, payload.subspan(kE2eCrcByte + 1U));
  }
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

}  // namespace hal::protocol
