// hal/can/can_frame.hpp: one classical CAN data frame as the bus layer moves it.
//
// Our bus (hal/excavator.dbc) uses classical CAN with 11-bit identifiers only, so the frame
// type holds exactly that: no extended identifiers, no remote requests, no CAN FD. Backends
// never hand out anything else (SocketCanBus filters the rest out in the kernel), which keeps
// every user of a frame free of flag checks. Fixed size, no heap.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace hal::can {

/// Largest 11-bit (standard) identifier.
inline constexpr std::uint16_t kMaxStandardId = 0x7FFU;
/// Classical CAN carries at most 8 data bytes.
inline constexpr std::uint8_t kMaxDataLength = 8U;

struct CanFrame {
  /// 11-bit identifier, 0 .. kMaxStandardId.
  std::uint16_t id = 0;
  /// Number of data bytes, 0 .. kMaxDataLength (for classical CAN the DLC is the length).
  std::uint8_t dlc = 0;
  /// Payload; bytes at and beyond `dlc` are zero in every frame a backend delivers.
  std::array<std::uint8_t, kMaxDataLength> data{};
  /// When the frame was received, in ns: the kernel's receive time (SO_TIMESTAMPNS,
  /// CLOCK_REALTIME) for SocketCanBus, the bus's virtual clock for VirtualBus. Ignored by send().
  std::int64_t timestamp_ns = 0;

  /// True when id and dlc are in range, i.e. the frame can go on the bus.
  [[nodiscard]] constexpr bool is_valid() const noexcept { return id <= kMaxStandardId && dlc <= kMaxDataLength; }

  /// The `dlc` bytes that go on the wire (an out-of-range dlc is clamped to 8 so that the
  /// span stays in bounds).
  [[nodiscard]] constexpr std::span<const std::uint8_t> payload() const noexcept {
    return std::span<const std::uint8_t>(data).first(std::min(dlc, kMaxDataLength));
  }

  /// Field by field, timestamp included.
  friend constexpr bool operator==(const CanFrame&, const CanFrame&) = default;
};

/// True when both frames carry the same message (id, length and payload bytes), whatever their
/// timestamps and whatever lies beyond the payload.
[[nodiscard]] constexpr bool carry_same_message(const CanFrame& a, const CanFrame& b) noexcept {
  return a.id == b.id && a.dlc == b.dlc && std::ranges::equal(a.payload(), b.payload());
}

/// A frame with the given identifier and payload. More than 8 bytes give an invalid frame
/// (dlc 9, first 8 bytes kept) that is_valid() and every send() refuse, rather than a frame
/// silently cut short.
[[nodiscard]] constexpr CanFrame make_frame(std::uint16_t id, std::span<const std::uint8_t> bytes) noexcept {
  CanFrame frame;
  frame.id = id;
  const bool fits = bytes.size() <= kMaxDataLength;
  const std::size_t copied = fits ? bytes.size() : std::size_t{kMaxDataLength};
  frame.dlc = fits ? static_cast<std::uint8_t>(copied) : static_cast<std::uint8_t>(kMaxDataLength + 1U);
  std::copy_n(bytes.begin(), copied, frame.data.begin());
  return frame;
}

}  // namespace hal::can
