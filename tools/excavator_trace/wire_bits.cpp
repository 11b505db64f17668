#include "tools/excavator_trace/wire_bits.hpp"

#include <array>
#include <cstddef>

namespace excavator::trace {
namespace {

using hal::can::LoggedFrame;
using hal::can::LoggedFrameType;

/// CRC delimiter, ACK slot and delimiter, end of frame, intermission: never stuffed.
constexpr unsigned kUnstuffedTailBits = 1 + 2 + 7 + 3;
/// SOF, identifier, control field and CRC of a frame without data: the stuffable bits.
constexpr unsigned kStuffableBitsStandard = 1 + 11 + 1 + 1 + 1 + 4 + 15;               // 34
constexpr unsigned kStuffableBitsExtended = 1 + 11 + 1 + 1 + 18 + 1 + 1 + 1 + 4 + 15;  // 54
constexpr std::size_t kMaxStuffableBits = kStuffableBitsExtended + 8 * 8;

bool counted(const LoggedFrame& frame) noexcept {
  return (frame.type == LoggedFrameType::data || frame.type == LoggedFrameType::remote) &&
         frame.length <= hal::can::kMaxDataLength;
}

/// The stuffable bits of `frame` as sent, SOF to the end of the CRC.
class FrameBits {
 public:
  explicit FrameBits(const LoggedFrame& frame) noexcept {
    const bool remote = frame.type == LoggedFrameType::remote;
    push(0, 1);  // SOF, dominant
    if (frame.extended) {
      push(frame.id >> 18U, 11);  // base identifier
      push(1, 1);                 // SRR, recessive
      push(1, 1);                 // IDE, recessive: extended
      push(frame.id, 18);         // identifier extension
      push(remote ? 1U : 0U, 1);  // RTR
      push(0, 2);                 // r1, r0
    } else {
      push(frame.id, 11);
      push(remote ? 1U : 0U, 1);  // RTR
      push(0, 2);                 // IDE (dominant: standard), r0
    }
    push(frame.len8_dlc != 0U ? frame.len8_dlc : frame.length, 4);
    for (const std::uint8_t byte : frame.payload()) push(byte, 8);
    push(can_crc15(std::span<const std::uint8_t>(bits_.data(), count_)), 15);
  }

  [[nodiscard]] std::span<const std::uint8_t> bits() const noexcept { return {bits_.data(), count_}; }

 private:
  /// Appends the low `width` bits of `value`, most significant first.
  void push(std::uint32_t value, unsigned width) noexcept {
    for (unsigned i = width; i > 0; --i) bits_[count_++] = static_cast<std::uint8_t>((value >> (i - 1U)) & 1U);
  }
  std::array<std::uint8_t, kMaxStuffableBits> bits_{};
  std::size_t count_ = 0;
};

unsigned stuff_bits(std::span<const std::uint8_t> bits) noexcept {
  unsigned stuffed = 0;
  std::uint8_t run_bit = 2;  // no bit yet
  unsigned run_length = 0;
  for (const std::uint8_t bit : bits) {
    if (bit == run_bit) {
      ++run_length;
    } else {
      run_bit = bit;
      run_length = 1;
    }
    if (run_length == 5) {  // the complementary stuff bit follows and starts the next run
      ++stuffed;
      run_bit = static_cast<std::uint8_t>(1U - bit);
      run_length = 1;
    }
  }
  return stuffed;
}

unsigned stuffable_bits(const LoggedFrame& frame) noexcept {
  return (frame.extended ? kStuffableBitsExtended : kStuffableBitsStandard) +
         8U * static_cast<unsigned>(frame.payload().size());
}

}  // namespace

std::uint16_t can_crc15(std::span<const std::uint8_t> bits) noexcept {
  std::uint16_t reg = 0;
  for (const std::uint8_t bit : bits) {
    const bool top = (((static_cast<unsigned>(reg) >> 14U) & 1U) ^ (bit & 1U)) != 0U;
    reg = static_cast<std::uint16_t>((static_cast<unsigned>(reg) << 1U) & 0x7FFFU);
    if (top) reg ^= 0x4599U;
  }
  return reg;
}

std::optional<unsigned> exact_wire_bits(const LoggedFrame& frame) noexcept {
  if (!counted(frame)) return std::nullopt;
  const FrameBits bits(frame);
  return static_cast<unsigned>(bits.bits().size()) + stuff_bits(bits.bits()) + kUnstuffedTailBits;
}

std::optional<unsigned> worst_case_wire_bits(const LoggedFrame& frame) noexcept {
  if (!counted(frame)) return std::nullopt;
  const unsigned stuffable = stuffable_bits(frame);
  return stuffable + (stuffable - 1U) / 4U + kUnstuffedTailBits;
}

}  // namespace excavator::trace
