#pragma once
/// One frame as a CAN log records it, of any kind a SocketCAN
/// interface can deliver: classical data and remote frames with 11- or 29-bit identifiers,
/// error frames, and CAN FD frames of up to 64 bytes, with when, where and which way it went.
///
/// CanFrame (can_frame.hpp) stays what our bus moves: classical 11-bit data frames only. A log
/// is wider than our bus (a recorder sees whatever else is on the wire, and logs come from
/// other tools), so the log format has its own frame type; to_can_frame() narrows a
/// LoggedFrame to a CanFrame where it is one. Fixed size (about 100 bytes), no heap.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "hal/can/can_bus.hpp"
#include "hal/can/can_frame.hpp"

namespace hal::can {

/// Largest 29-bit (extended) identifier (CAN_EFF_MASK).
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFU;
/// A CAN FD frame carries at most 64 data bytes.
inline constexpr std::uint8_t kMaxFdDataLength = 64U;
/// Largest raw data length code: a classical frame may send DLC 9..15 for 8 bytes.
inline constexpr std::uint8_t kMaxRawDlc = 15U;

/// True for the lengths a CAN FD frame can have: its 4-bit DLC 0..15 stands for 0..8, 12,
/// 16, 20, 24, 32, 48 or 64 bytes (ISO 11898-1). O(1).
[[nodiscard]] constexpr bool is_fd_length(std::size_t length) noexcept {
  return length <= 8U || length == 12U || length == 16U || length == 20U || length == 24U || length == 32U ||
         length == 48U || length == 64U;
}

/// The bits of a CAN FD frame's flags (struct canfd_frame's `flags`, the digit after "##").
namespace fd_flag {
inline constexpr std::uint8_t kBitRateSwitch = 0x01U;        ///< CANFD_BRS: data phase at the fast rate
inline constexpr std::uint8_t kErrorStateIndicator = 0x02U;  ///< CANFD_ESI: sender is error passive
inline constexpr std::uint8_t kFdFormat = 0x04U;             ///< CANFD_FDF: newer kernels mark every FD frame with it
}  // namespace fd_flag

enum class LoggedFrameType : std::uint8_t {
  data,    ///< classical data frame, 0..8 bytes
  remote,  ///< classical remote request: `length` is the requested length, no data bytes
  error,   ///< SocketCAN error frame: `id` holds the error classes (error_frame.hpp), 0..8 detail bytes
  fd,      ///< CAN FD data frame: one of the FD lengths (is_fd_length), flags in `fd_flags`
};

/// "data", "remote", "error", "fd": the kind's name, for tools and messages. O(1).
[[nodiscard]] constexpr std::string_view to_string(LoggedFrameType type) noexcept {
  switch (type) {
    case LoggedFrameType::data: return "data";
    case LoggedFrameType::remote: return "remote";
    case LoggedFrameType::error: return "error";
    case LoggedFrameType::fd: return "fd";
  }
  return "unknown";
}

/// Who put the frame on the bus, as candump -x records it.
enum class FrameDirection : std::uint8_t {
  unknown,      ///< the log does not say (candump without -x)
  received,     ///< " R": sent by another node
  transmitted,  ///< " T": sent by the recording host
};

/// An interface name as a value: 1..15 printable characters without spaces, stored in place.
class InterfaceName {
 public:
  /// An empty name; from() makes a usable one.
  constexpr InterfaceName() noexcept = default;

  /// The name `text`, or nullopt when it is empty, longer than kMaxInterfaceNameLength, or
  /// holds a space or a control character (it would break a log line). O(length).
  [[nodiscard]] static constexpr std::optional<InterfaceName> from(std::string_view text) noexcept {
    if (text.empty() || text.size() > kMaxInterfaceNameLength) return std::nullopt;
    InterfaceName name;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c <= 0x20U || c == 0x7FU) return std::nullopt;
      name.chars_[i] = text[i];
    }
    name.length_ = static_cast<std::uint8_t>(text.size());
    return name;
  }

  [[nodiscard]] constexpr std::string_view view() const noexcept { return {chars_.data(), length_}; }
  [[nodiscard]] constexpr bool empty() const noexcept { return length_ == 0; }

  friend constexpr bool operator==(const InterfaceName& a, const InterfaceName& b) noexcept {
    return a.view() == b.view();
  }

 private:
  std::array<char, kMaxInterfaceNameLength> chars_{};
  std::uint8_t length_ = 0;
};

/// One logged frame. The reader (candump_log.hpp) fills every field and leaves the bytes at
/// and beyond `length` zero; the writer refuses a frame whose fields are out of the ranges
/// documented here, naming the field.
struct LoggedFrame {
  LoggedFrameType type = LoggedFrameType::data;
  /// 29-bit identifier (written with 8 hex digits). Always false for error frames.
  bool extended = false;
  /// 0..0x7FF, or 0..kMaxExtendedId when extended; for an error frame its error classes
  /// (the identifier without CAN_ERR_FLAG), 0..kMaxExtendedId.
  std::uint32_t id = 0;
  /// Data bytes (data, error: 0..8; fd: is_fd_length), or the requested length of a remote
  /// request (0..8).
  std::uint8_t length = 0;
  /// Raw DLC 9..kMaxRawDlc of a classical frame of length 8 that was sent with one ("_9".."_F"
  /// in the log); 0 when the DLC is the length.
  std::uint8_t len8_dlc = 0;
  /// FD frames: the flags digit (fd_flag bits, 0..15); 0 for every other type.
  std::uint8_t fd_flags = 0;
  std::array<std::uint8_t, kMaxFdDataLength> data{};
  /// Logged time in ns since the epoch (the log has µs resolution).
  std::int64_t timestamp_ns = 0;
  InterfaceName interface_name;
  FrameDirection direction = FrameDirection::unknown;

  [[nodiscard]] constexpr bool bit_rate_switch() const noexcept {
    return type == LoggedFrameType::fd && (fd_flags & fd_flag::kBitRateSwitch) != 0U;
  }
  [[nodiscard]] constexpr bool error_state_indicator() const noexcept {
    return type == LoggedFrameType::fd && (fd_flags & fd_flag::kErrorStateIndicator) != 0U;
  }

  /// The data bytes: none for a remote request, else the first `length` (clamped to 64 so
  /// that the span stays in bounds).
  [[nodiscard]] constexpr std::span<const std::uint8_t> payload() const noexcept {
    if (type == LoggedFrameType::remote) return {};
    return std::span<const std::uint8_t>(data).first(std::min(length, kMaxFdDataLength));
  }

  /// Field by field, timestamp, interface and direction included.
  friend constexpr bool operator==(const LoggedFrame&, const LoggedFrame&) = default;
};

/// The classical 11-bit data frame `frame` is, or nullopt for every other kind (extended
/// identifier, remote, error or FD frame) or a length above 8. Keeps id, length, data and
/// timestamp; a raw DLC above 8 becomes dlc 8 (CanFrame's DLC is its length). O(1).
[[nodiscard]] constexpr std::optional<CanFrame> to_can_frame(const LoggedFrame& frame) noexcept {
  if (frame.type != LoggedFrameType::data || frame.extended || frame.id > kMaxStandardId ||
      frame.length > kMaxDataLength) {
    return std::nullopt;
  }
  CanFrame can;
  can.id = static_cast<std::uint16_t>(frame.id);
  can.dlc = frame.length;
  std::copy_n(frame.data.begin(), frame.length, can.data.begin());
  can.timestamp_ns = frame.timestamp_ns;
  return can;
}

/// `frame` as received on `interface_name`: a classical standard data frame, direction
/// unknown. An out-of-range id or dlc is kept as it is (the writer then refuses it, rather
/// than logging a different frame); bytes beyond dlc are not copied. O(1).
[[nodiscard]] constexpr LoggedFrame to_logged_frame(const CanFrame& frame,
                                                    const InterfaceName& interface_name) noexcept {
  LoggedFrame logged;
  logged.id = frame.id;
  logged.length = frame.dlc;
  const auto payload = frame.payload();
  std::copy(payload.begin(), payload.end(), logged.data.begin());
  logged.timestamp_ns = frame.timestamp_ns;
  logged.interface_name = interface_name;
  return logged;
}

}  // namespace hal::can
