// tests/hal_protocol/reference_codec.cpp
#include "reference_codec.hpp"

#include <algorithm>
#include <stdexcept>

namespace hal_protocol_test {
namespace {

std::uint8_t crc8_bitwise(std::uint8_t reg, std::span<const std::uint8_t> data) {
  for (const std::uint8_t byte : data) {
    reg = static_cast<std::uint8_t>(reg ^ byte);
    for (int bit = 0; bit < 8; ++bit) {
      const bool top = (reg & 0x80U) != 0U;
      reg = static_cast<std::uint8_t>(reg << 1U);
      if (top) {
        reg = static_cast<std::uint8_t>(reg ^ 0x1DU);
      }
    }
  }
  return reg;
}

}  // namespace

std::vector<unsigned> bit_positions(const DbcSignal& signal) {
  std::vector<unsigned> positions;
  if (signal.little_endian) {
    for (unsigned i = 0; i < signal.length; ++i) {
      positions.push_back(signal.start + i);
    }
    return positions;
  }
  // Motorola: start is the MSB; go down within a byte, then to bit 7 of the next byte.
  unsigned position = signal.start;
  for (unsigned i = 0; i < signal.length; ++i) {
    positions.push_back(position);
    position = (position % 8U == 0U) ? position + 15U : position - 1U;
  }
  std::reverse(positions.begin(), positions.end());
  return positions;
}

void put_raw(Frame& frame, const DbcSignal& signal, std::int64_t raw) {
  const auto bits = static_cast<std::uint64_t>(raw);
  const std::vector<unsigned> positions = bit_positions(signal);
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const unsigned position = positions[k];
    if (position >= 64U) {
      throw std::out_of_range(signal.name + " runs off the frame");
    }
    const auto mask = static_cast<std::uint8_t>(1U << (position % 8U));
    if (((bits >> k) & 1U) != 0U) {
      frame[position / 8U] = static_cast<std::uint8_t>(frame[position / 8U] | mask);
    } else {
      frame[position / 8U] = static_cast<std::uint8_t>(frame[position / 8U] & ~mask);
    }
  }
}

std::int64_t get_raw(const Frame& frame, const DbcSignal& signal) {
  const std::vector<unsigned> positions = bit_positions(signal);
  std::uint64_t bits = 0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const unsigned position = positions[k];
    if (((static_cast<unsigned>(frame[position / 8U]) >> (position % 8U)) & 1U) != 0U) {
      bits |= std::uint64_t{1} << k;
    }
  }
  if (signal.is_signed && signal.length < 64U && ((bits >> (signal.length - 1U)) & 1U) != 0U) {
    bits |= ~std::uint64_t{0} << signal.length;
  }
  return static_cast<std::int64_t>(bits);
}

std::uint8_t reference_e2e_crc(std::uint16_t data_id, std::span<const std::uint8_t> payload) {
  const std::array<std::uint8_t, 2> id{static_cast<std::uint8_t>(data_id & 0xFFU),
                                       static_cast<std::uint8_t>(data_id >> 8U)};
  std::uint8_t reg = crc8_bitwise(0x00U, id);
  if (payload.size() > 1U) {
    reg = crc8_bitwise(reg, payload.subspan(1));
  }
  return reg;
}

std::uint8_t reference_crc8_sae_j1850(std::span<const std::uint8_t> data) {
  return static_cast<std::uint8_t>(crc8_bitwise(0xFFU, data) ^ 0xFFU);
}

Frame reference_frame(const DbcMessage& message, const std::vector<std::int64_t>& payload_raws, std::uint8_t counter) {
  Frame frame{};
  const std::vector<const DbcSignal*> payload = message.payload();
  if (payload.size() != payload_raws.size()) {
    throw std::invalid_argument("reference_frame: one raw value per payload signal");
  }
  for (std::size_t i = 0; i < payload.size(); ++i) {
    put_raw(frame, *payload[i], payload_raws[i]);
  }
  put_raw(frame, *message.signal("E2eCounter"), counter & 0x0F);
  const auto crc = reference_e2e_crc(static_cast<std::uint16_t>(message.e2e_data_id),
                                     std::span<const std::uint8_t>(frame.data(), message.dlc));
  put_raw(frame, *message.signal("E2eCrc"), crc);
  return frame;
}

}  // namespace hal_protocol_test
