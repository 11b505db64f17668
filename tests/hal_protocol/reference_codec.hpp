#pragma once
/// A bit-by-bit reference packer driven by the test's
/// own DBC reader. Slow and obvious on purpose: it walks every signal bit along the DBC bit
/// numbering (Intel upwards from the LSB, Motorola in the "sawtooth" from the MSB), where the
/// generated codec uses shifts of 64-bit frame words. Agreement of the two is the proof.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "dbc_reader.hpp"

namespace hal_protocol_test {

using Frame = std::array<std::uint8_t, 8>;

/// Frame bit positions (8 * byte + bit) of `signal`, least significant bit first.
[[nodiscard]] std::vector<unsigned> bit_positions(const DbcSignal& signal);

/// Writes the low `length` bits of `raw` (two's complement if negative) into `frame`.
void put_raw(Frame& frame, const DbcSignal& signal, std::int64_t raw);

/// Reads the field of `signal`, sign-extended if the signal is signed.
[[nodiscard]] std::int64_t get_raw(const Frame& frame, const DbcSignal& signal);

/// Bitwise E2E CRC: CRC-8 polynomial 0x1D, register 0x00, no final XOR, over data ID low
/// byte, data ID high byte and payload[1..] (hal/protocol/e2e_frame.hpp states why that is
/// the AUTOSAR profile 1 result).
[[nodiscard]] std::uint8_t reference_e2e_crc(std::uint16_t data_id, std::span<const std::uint8_t> payload);

/// Bitwise CRC-8 SAE J1850 as standardised: init 0xFF, final XOR 0xFF.
[[nodiscard]] std::uint8_t reference_crc8_sae_j1850(std::span<const std::uint8_t> data);

/// Complete reference frame: payload signals (raws in DBC payload order), counter, CRC.
[[nodiscard]] Frame reference_frame(const DbcMessage& message, const std::vector<std::int64_t>& payload_raws,
                                    std::uint8_t counter);

}  // namespace hal_protocol_test
