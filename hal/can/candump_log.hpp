// hal/can/candump_log.hpp: the can-utils candump log format, the one reader and writer of it
// in this project (every program and script that touches a trace goes through it, directly
// or through excavator-trace).
//
// A line (candump -l / -L, what canplayer reads; can-utils lib.c sprint_canframe and
// parse_canframe):
//   (1700000000.123456) vcan0 123#DEADBEEF
// seconds since the epoch (candump: at least 10 digits, zero padded; python-can: unpadded),
// '.', exactly 6 digits of microseconds, ')', one or more spaces (candump right-aligns the
// names when it records several interfaces), the interface name, one space, the frame:
//   123#            standard identifier, 3 upper-case hex digits, no data
//   123#0011AABB    data bytes as pairs of upper-case hex digits, no separators
//   123#1122334455667788_C   8 bytes sent with the raw DLC 9..F (candump -8)
//   123#R  123#R4  123#R8_9  remote request, with its length and raw DLC when not zero
//   1ABCDE12#00     29-bit extended identifier, 8 hex digits
//   20000080#00000000000000  error frame: CAN_ERR_FLAG | error classes, 8 hex digits
//   123##1AABB      CAN FD: '##', one hex digit of flags (BRS 1, ESI 2, FDF 4), 0..64 bytes
//                   of one of the FD lengths (is_fd_length)
// and candump -x (python-can always) appends " R" or " T" (received / transmitted).
//
// The writer produces exactly candump's text for every frame the reader returns; the reader
// also takes what can-utils accepts besides: lower-case hex digits and a '.' between data
// bytes (or after the FD flags), and a trailing "\n", "\r\n" or other blanks. It refuses
// everything else with the column and the reason. Neither side allocates; describe() does,
// for messages.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hal/can/can_bus.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/logged_frame.hpp"
#include "hal/can/result.hpp"

namespace hal::can {

/// Why a frame cannot be written as a log line.
enum class CandumpFormatError : std::uint8_t {
  buffer_too_small,         ///< the caller's buffer is shorter than the line
  identifier_out_of_range,  ///< above 0x7FF (standard) or kMaxExtendedId (extended, error classes)
  length_out_of_range,      ///< above 8 (data, remote, error), or not an FD length (fd)
  raw_dlc_out_of_range,     ///< len8_dlc not 0 or 9..15, or set on a frame that is not 8 bytes classical
  fd_flags_out_of_range,    ///< fd_flags above 15, or set on a frame that is not FD
  extended_error_frame,     ///< an error frame marked extended (its identifier is its classes)
  no_interface_name,        ///< the frame's interface name is empty
  name_width_out_of_range,  ///< the requested name width is above kMaxInterfaceNameLength
  negative_timestamp,       ///< the format has no sign
};

/// Longest line format_candump_log_line() writes, '\n' included: "(" 10 digits "." 6 digits
/// ") " name (padded to at most 15) " " 8 id digits "##" flag 64 bytes " T" "\n". A buffer of
/// this size always suffices.
inline constexpr std::size_t kMaxCandumpLineLength =
    1 + 10 + 1 + 6 + 1 + 1 + kMaxInterfaceNameLength + 1 + 8 + 2 + 1 + 2U * kMaxFdDataLength + 2 + 1;
using CandumpLineBuffer = std::array<char, kMaxCandumpLineLength>;

/// Writes the log line of `frame` with '\n' into `buffer` and returns it as a view into
/// `buffer`: the timestamp truncated to µs (as the kernel's own conversion for candump does),
/// the interface name right-aligned to `name_width` characters (candump pads to its longest
/// interface name; 0 or a width below the name's length: no padding), and the frame in
/// candump's canonical text (upper-case hex, 3 or 8 identifier digits, no separators).
/// Fails, naming the field, for a frame outside LoggedFrame's documented ranges, a negative
/// timestamp, a name_width above 15, or a buffer shorter than the line. O(length); no allocation.
[[nodiscard]] Result<std::string_view, CandumpFormatError> format_candump_log_line(const LoggedFrame& frame,
                                                                                   std::span<char> buffer,
                                                                                   std::size_t name_width = 0) noexcept;

/// Formats the classical frames of one interface (what our bus moves) as candump log lines.
class CandumpLogWriter {
 public:
  /// Longest line format() writes, '\n' included: "(" 10 digits "." 6 digits ") " name " "
  /// "123#" 16 hex digits "\n". A buffer of this size always suffices for a CanFrame.
  static constexpr std::size_t kMaxLineLength = 1 + 10 + 1 + 6 + 1 + 1 + kMaxInterfaceNameLength + 1 + 4 + 16 + 1;
  using LineBuffer = std::array<char, kMaxLineLength>;

  /// A writer for `interface_name`. Fails, with the reason, for an empty name, one longer than
  /// 15 characters, or one with whitespace or control characters (they would break the line).
  [[nodiscard]] static Result<CandumpLogWriter, std::string_view> for_interface(
      std::string_view interface_name) noexcept;

  /// Writes the line of `frame` as received on this interface (format_candump_log_line of
  /// to_logged_frame). Fails with identifier_out_of_range or length_out_of_range for a frame
  /// that is not valid, negative_timestamp, or buffer_too_small. O(dlc); no allocation.
  [[nodiscard]] Result<std::string_view, CandumpFormatError> format(const CanFrame& frame,
                                                                    std::span<char> buffer) const noexcept;

  [[nodiscard]] std::string_view interface_name() const noexcept { return name_.view(); }

 private:
  explicit CandumpLogWriter(InterfaceName name) noexcept : name_(name) {}
  InterfaceName name_;
};

/// Where and why a line is not a candump log line.
struct CandumpParseError {
  /// 1-based column of the first character that is wrong (one past the end when something
  /// is missing at the end).
  std::size_t column = 1;
  /// What was expected there (static text).
  std::string_view reason;
};

/// Reads one candump log line (see the top of this file) into a LoggedFrame; the interface
/// name is copied, so the frame outlives the line. Fails with the column and the reason for
/// an empty line, a malformed timestamp, interface name or frame, an identifier, length or
/// raw DLC out of range, a remote or FD error frame, or text after the frame other than
/// " R" / " T". O(line length); no allocation.
[[nodiscard]] Result<LoggedFrame, CandumpParseError> parse_candump_log_line(std::string_view line) noexcept;

/// Lower-case name of the enumerator, for logs and test messages.
[[nodiscard]] std::string_view to_string(CandumpFormatError error) noexcept;

/// "column 12: <reason>", for error messages.
[[nodiscard]] std::string describe(const CandumpParseError& error);

}  // namespace hal::can
