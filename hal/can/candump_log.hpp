// hal/can/candump_log.hpp: one line of the can-utils candump log format, written and read.
//
// The format (candump -L / -l, read by canplayer; can-utils lib.c sprint_canframe):
//   (1700000000.123456) vcan0 123#DEADBEEF
// seconds since the epoch with at least 10 digits (zero padded) and exactly 6 digits of
// microseconds, one space, the interface name, one space, the frame:
//   123#            standard identifier, 3 upper-case hex digits, DLC 0
//   123#0011AABB    data bytes as pairs of upper-case hex digits, no separators
//   123#R  123#R4   remote request, optionally with its length (one hex digit)
//   12345678#00     29-bit extended identifier, 8 hex digits
//   20000040#...    error frame (CAN_ERR_FLAG, 8 hex digits)
//   123##1AABB      CAN FD: '##' and one hex digit of flags
// and candump -x appends " R" or " T" (received / transmitted by this host). With several
// interfaces candump right-aligns the names, so more than one space may precede a name.
//
// Our bus carries only classical 11-bit data frames (CanFrame), so the writer produces only
// those, and the reader returns standard data and remote frames and reports the other frame
// types as `unsupported_frame` (a valid line, just not one this bus can carry), separately
// from `malformed` lines. Neither side allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hal/can/can_bus.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/result.hpp"

namespace hal::can {

enum class CandumpFormatError : std::uint8_t {
  buffer_too_small,    ///< the caller's buffer is shorter than the line
  invalid_frame,       ///< id above 0x7FF or dlc above 8
  negative_timestamp,  ///< the format has no sign
};

/// Formats frames received on one interface as candump log lines.
class CandumpLogWriter {
 public:
  /// Longest line format() writes, '\n' included: "(" 10 digits "." 6 digits ") " name " "
  /// "123#" 16 hex digits "\n". A buffer of this size always suffices.
  static constexpr std::size_t kMaxLineLength = 1 + 10 + 1 + 6 + 1 + 1 + kMaxInterfaceNameLength + 1 + 4 + 16 + 1;
  using LineBuffer = std::array<char, kMaxLineLength>;

  /// A writer for `interface_name`. Fails, with the reason, for an empty name, one longer than
  /// 15 characters, or one with whitespace or control characters (they would break the line).
  [[nodiscard]] static Result<CandumpLogWriter, std::string_view> for_interface(std::string_view interface_name) noexcept;

  /// Writes the line for `frame`, stamped with frame.timestamp_ns (truncated to µs, as the
  /// kernel's own conversion for candump does), followed by '\n', into `buffer`, and returns
  /// it as a view into `buffer`. O(dlc); no allocation.
  [[nodiscard]] Result<std::string_view, CandumpFormatError> format(const CanFrame& frame,
                                                                   std::span<char> buffer) const noexcept;

  [[nodiscard]] std::string_view interface_name() const noexcept { return {name_.data(), name_length_}; }

 private:
  CandumpLogWriter() = default;
  std::array<char, kMaxInterfaceNameLength> name_{};
  std::size_t name_length_ = 0;
};

/// Who put the frame on the bus, when candump -x says so.
enum class CandumpDirection : std::uint8_t { unknown, received, transmitted };

struct CandumpLogEntry {
  /// A view into the parsed line: valid as long as the line's characters are.
  std::string_view interface_name;
  /// id, dlc and data; timestamp_ns is the logged time (µs resolution).
  CanFrame frame;
  /// "123#R": a remote request; frame.dlc is the requested length and the data are zero.
  bool remote_request = false;
  CandumpDirection direction = CandumpDirection::unknown;
};

struct CandumpParseError {
  enum class Kind : std::uint8_t {
    malformed,          ///< not a candump log line
    unsupported_frame,  ///< a valid line for a frame this bus does not carry (extended, error, FD)
  };
  Kind kind = Kind::malformed;
  /// 1-based column of the first character that is wrong.
  std::size_t column = 1;
  /// What was expected there (static text).
  std::string_view reason;
};

/// Reads one candump log line; a trailing "\n" or "\r\n" (and other trailing whitespace) is
/// ignored. Hex digits may be upper or lower case, data bytes may be separated by '.', as
/// can-utils accepts. O(line length); no allocation.
[[nodiscard]] Result<CandumpLogEntry, CandumpParseError> parse_candump_log_line(std::string_view line) noexcept;

/// Lower-case names of the enumerators, for logs and test messages.
[[nodiscard]] std::string_view to_string(CandumpFormatError error) noexcept;
[[nodiscard]] std::string_view to_string(CandumpParseError::Kind kind) noexcept;

/// "column 12: <reason>" or "column 12: unsupported frame: <reason>", for error messages.
[[nodiscard]] std::string describe(const CandumpParseError& error);

}  // namespace hal::can
