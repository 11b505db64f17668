#pragma once
/// How many bit times a logged frame took on the bus.
///
/// A classical frame on the wire (ISO 11898-1): SOF, the identifier (11 bits; or 11, SRR, IDE
/// and 18 more for a 29-bit one), RTR, IDE/r1, r0, the 4-bit DLC, 8 bits per data byte (none
/// for a remote request), the 15-bit CRC; then CRC delimiter, ACK slot and delimiter, 7 bits of
/// end of frame and 3 of intermission (13 bits in all, never stuffed). From SOF to the end of
/// the CRC a complementary stuff bit follows every five equal bits. The exact count needs the
/// real bits, CRC included; the worst case is floor((stuffable bits - 1) / 4) stuff bits
/// (Davis et al., "Controller Area Network (CAN) schedulability analysis", 2007), the budget
/// docs/PROTOCOL.md plans the bus load with.
///
/// Error frames (a controller's report, not a frame on the wire) and CAN FD frames (their data
/// phase runs at another bit rate) have no count here.
#include <cstdint>
#include <optional>
#include <span>

#include "hal/can/logged_frame.hpp"

namespace excavator::trace {

/// CRC-15/CAN (polynomial 0x4599, initial value 0) over `bits`, one bit per element (0 or 1),
/// first transmitted first. O(bits).
[[nodiscard]] std::uint16_t can_crc15(std::span<const std::uint8_t> bits) noexcept;

/// Bit times of `frame` with its actual stuff bits and the 3-bit intermission; nullopt for
/// error and FD frames. The DLC field is len8_dlc when the frame has one, else its length.
/// O(length).
[[nodiscard]] std::optional<unsigned> exact_wire_bits(const hal::can::LoggedFrame& frame) noexcept;

/// Bit times of `frame` with the most stuff bits its length allows (the planning budget);
/// nullopt for error and FD frames. O(1).
[[nodiscard]] std::optional<unsigned> worst_case_wire_bits(const hal::can::LoggedFrame& frame) noexcept;

}  // namespace excavator::trace
