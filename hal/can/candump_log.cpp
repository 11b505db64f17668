#include "hal/can/candump_log.hpp"

#include <algorithm>
#include <limits>
#include <optional>

namespace hal::can {
namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;
constexpr std::int64_t kNanosecondsPerMicrosecond = 1'000;
constexpr std::size_t kSecondsDigits = 10;  // candump prints "%010lu"; int64 ns never need more
constexpr std::size_t kMicrosecondsDigits = 6;
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::size_t kCanXlPriorityDigits = 5;         // "%02X%03X#" of newer can-utils
constexpr std::uint32_t kErrorFrameFlag = 0x20000000U;  // CAN_ERR_FLAG
/// CAN_EFF_FLAG and CAN_RTR_FLAG: never part of a logged identifier.
constexpr std::uint32_t kFlagBitsAboveErrorFlag = 0xC0000000U;
constexpr std::string_view kUpperHexDigits = "0123456789ABCDEF";
/// The latest time in int64 nanoseconds: 9223372036.854775 s (the µs below it).
constexpr std::uint64_t kMaxSeconds =
    static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / kNanosecondsPerSecond);
constexpr std::uint64_t kMaxMicrosecondsInLastSecond = static_cast<std::uint64_t>(
    (std::numeric_limits<std::int64_t>::max() % kNanosecondsPerSecond) / kNanosecondsPerMicrosecond);

/// Writes `value` as exactly `digits` decimal digits, zero padded, at `out`.
void put_decimal(std::uint64_t value, std::size_t digits, char* out) noexcept {
  for (std::size_t i = digits; i > 0; --i) {
    out[i - 1] = static_cast<char>('0' + value % 10U);
    value /= 10U;
  }
}

/// Writes `value` as exactly `digits` upper-case hex digits at `out`.
void put_hex(std::uint32_t value, std::size_t digits, char* out) noexcept {
  for (std::size_t i = digits; i > 0; --i) {
    out[i - 1] = kUpperHexDigits[value & 0xFU];
    value >>= 4U;
  }
}

/// Value of a hex digit, or 16 for any other character.
constexpr std::uint8_t hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return static_cast<std::uint8_t>(c - '0');
  if (c >= 'A' && c <= 'F') return static_cast<std::uint8_t>(c - 'A' + 10);
  if (c >= 'a' && c <= 'f') return static_cast<std::uint8_t>(c - 'a' + 10);
  return 16;
}
constexpr bool is_hex_digit(char c) noexcept { return hex_value(c) < 16; }
constexpr bool is_decimal_digit(char c) noexcept { return c >= '0' && c <= '9'; }
constexpr bool is_trailing_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
/// Characters that cannot be part of an interface name in a log line.
constexpr bool ends_name(char c) noexcept { return static_cast<unsigned char>(c) <= 0x20U || c == 0x7F; }

CandumpParseError malformed_at(std::size_t index, std::string_view reason) noexcept { return {index + 1, reason}; }

/// The line being read and the index of the next character.
struct Cursor {
  std::string_view line;
  std::size_t index = 0;

  [[nodiscard]] char peek(std::size_t ahead = 0) const noexcept {
    return index + ahead < line.size() ? line[index + ahead] : '\0';
  }
  [[nodiscard]] bool at_end() const noexcept { return index >= line.size(); }
};

using Problem = std::optional<CandumpParseError>;

/// "(SECONDS.MICROSECONDS)" → timestamp in ns.
Problem read_timestamp(Cursor& at, std::int64_t& timestamp_ns) noexcept {
  if (at.peek() != '(') return malformed_at(at.index, "expected '(' opening the timestamp");
  ++at.index;
  const std::size_t seconds_start = at.index;
  std::uint64_t seconds = 0;
  while (is_decimal_digit(at.peek())) {
    seconds = seconds * 10U + static_cast<std::uint64_t>(at.peek() - '0');
    if (seconds > kMaxSeconds) return malformed_at(seconds_start, "timestamp seconds out of range");
    ++at.index;
  }
  if (at.index == seconds_start) return malformed_at(at.index, "expected the timestamp's seconds (decimal digits)");
  if (at.peek() != '.') return malformed_at(at.index, "expected '.' between the timestamp's seconds and microseconds");
  ++at.index;
  std::uint64_t microseconds = 0;
  for (std::size_t i = 0; i < kMicrosecondsDigits; ++i) {
    if (!is_decimal_digit(at.peek())) return malformed_at(at.index, "expected 6 digits of microseconds");
    microseconds = microseconds * 10U + static_cast<std::uint64_t>(at.peek() - '0');
    ++at.index;
  }
  if (is_decimal_digit(at.peek())) return malformed_at(at.index, "expected exactly 6 digits of microseconds");
  if (at.peek() != ')') return malformed_at(at.index, "expected ')' closing the timestamp");
  if (seconds == kMaxSeconds && microseconds > kMaxMicrosecondsInLastSecond) {
    return malformed_at(seconds_start, "timestamp seconds out of range");
  }
  ++at.index;
  timestamp_ns = static_cast<std::int64_t>(seconds) * kNanosecondsPerSecond +
                 static_cast<std::int64_t>(microseconds) * kNanosecondsPerMicrosecond;
  return std::nullopt;
}

/// One or more spaces (candump right-aligns names), the interface name, one space.
Problem read_interface_name(Cursor& at, InterfaceName& name) noexcept {
  if (at.at_end()) return malformed_at(at.index, "expected the interface name after the timestamp");
  if (at.peek() != ' ') return malformed_at(at.index, "expected a space after the timestamp");
  while (at.peek() == ' ') ++at.index;
  const std::size_t start = at.index;
  while (!at.at_end() && !ends_name(at.peek())) ++at.index;
  const std::string_view text = at.line.substr(start, at.index - start);
  if (text.empty()) return malformed_at(at.index, "expected the interface name");
  if (text.size() > kMaxInterfaceNameLength) return malformed_at(start, "interface name longer than 15 characters");
  if (at.at_end()) return malformed_at(at.index, "expected the frame (ID#DATA) after the interface name");
  if (at.peek() != ' ') return malformed_at(at.index, "expected a space after the interface name");
  ++at.index;
  // Cannot fail: the text is 1..15 characters, none of which ends a name.
  name = InterfaceName::from(text).value_or(InterfaceName{});
  return std::nullopt;
}

/// `digits` hex digits (at most 8) → value; the caller has checked that they are hex digits.
std::uint32_t hex_number(std::string_view digits) noexcept {
  std::uint32_t value = 0;
  for (const char c : digits) value = (value << 4U) | hex_value(c);
  return value;
}

/// "ID#": 3 digits (standard), or 8 digits (extended, or an error frame with CAN_ERR_FLAG).
Problem read_identifier(Cursor& at, LoggedFrame& frame) noexcept {
  const std::size_t start = at.index;
  std::size_t digits = 0;
  while (is_hex_digit(at.peek(digits))) ++digits;
  const char after = at.peek(digits);
  if (after != '#') {
    if (digits == 0 && (after == '\0' || after == ' ')) return malformed_at(start, "expected the frame (ID#DATA)");
    if (after == '\0' || after == ' ') return malformed_at(start + digits, "expected '#' after the identifier");
    return malformed_at(start + digits, "identifier is not hexadecimal");
  }
  if (digits == kExtendedIdDigits) {
    const std::uint32_t value = hex_number(at.line.substr(start, digits));
    if ((value & kFlagBitsAboveErrorFlag) != 0U) {
      return malformed_at(start, "identifier above 1FFFFFFF (only an error frame, 2xxxxxxx or 3xxxxxxx, goes higher)");
    }
    if ((value & kErrorFrameFlag) != 0U) {
      frame.type = LoggedFrameType::error;
      frame.id = value & kMaxExtendedId;
    } else {
      frame.extended = true;
      frame.id = value;
    }
  } else if (digits == kStandardIdDigits) {
    const std::uint32_t value = hex_number(at.line.substr(start, digits));
    if (value > kMaxStandardId) return malformed_at(start, "standard identifier above 7FF");
    frame.id = value;
  } else if (digits == kCanXlPriorityDigits) {
    return malformed_at(start, "5-digit identifier: CAN XL frames are not supported");
  } else {
    return malformed_at(start, "identifier must have 3 hex digits (standard) or 8 (extended)");
  }
  at.index += digits + 1;  // the digits and '#'
  return std::nullopt;
}

/// After "R": an optional length digit 0..8, and after 8 an optional "_" raw DLC 9..F.
Problem read_remote_request(Cursor& at, LoggedFrame& frame) noexcept {
  ++at.index;  // 'R' or 'r'
  if (at.at_end() || at.peek() == ' ') return std::nullopt;
  const std::uint8_t length = hex_value(at.peek());
  if (length > kMaxDataLength) return malformed_at(at.index, "expected the remote request's length, 0 to 8");
  frame.length = length;
  ++at.index;
  if (at.peek() != '_') return std::nullopt;
  if (length != kMaxDataLength) return malformed_at(at.index, "'_' raw DLC is only valid after the remote length 8");
  const std::uint8_t raw_dlc = hex_value(at.peek(1));
  if (raw_dlc <= kMaxDataLength || raw_dlc > kMaxRawDlc) {
    return malformed_at(at.index + 1, "expected a raw DLC 9 to F after '_'");
  }
  frame.len8_dlc = raw_dlc;
  at.index += 2;
  return std::nullopt;
}

/// After "##": the one hex digit of FD flags.
Problem read_fd_flags(Cursor& at, LoggedFrame& frame) noexcept {
  const std::uint8_t flags = hex_value(at.peek());
  if (flags > 15) return malformed_at(at.index, "expected the CAN FD flags (one hex digit) after '##'");
  frame.fd_flags = flags;
  ++at.index;
  return std::nullopt;
}

/// Data bytes, pairs of hex digits, optionally separated by '.' (and for FD a '.' after the
/// flags, as lib.c writes with separators); up to 8 bytes classical, 64 FD.
Problem read_data(Cursor& at, LoggedFrame& frame) noexcept {
  const bool fd = frame.type == LoggedFrameType::fd;
  const std::size_t max_length = fd ? kMaxFdDataLength : kMaxDataLength;
  const std::size_t start = at.index;
  std::size_t length = 0;
  while (!at.at_end() && at.peek() != ' ' && at.peek() != '_') {
    if (at.peek() == '.' && (length > 0 || fd) && is_hex_digit(at.peek(1))) ++at.index;
    const std::uint8_t high = hex_value(at.peek());
    if (high > 15) return malformed_at(at.index, "data must be pairs of hex digits");
    const std::uint8_t low = hex_value(at.peek(1));
    if (low > 15) {
      return (at.peek(1) == '\0' || at.peek(1) == ' ' || at.peek(1) == '_')
                 ? malformed_at(at.index, "odd number of hex digits in the data")
                 : malformed_at(at.index + 1, "data must be pairs of hex digits");
    }
    if (length == max_length) {
      return fd ? malformed_at(at.index, "more than 64 data bytes")
                : malformed_at(at.index, "more than 8 data bytes (CAN FD frames are written ID##FLAGSDATA)");
    }
    frame.data[length] = static_cast<std::uint8_t>((high << 4U) | low);
    ++length;
    at.index += 2;
  }
  if (fd && !is_fd_length(length)) {
    return malformed_at(start, "CAN FD data must be 0 to 8, 12, 16, 20, 24, 32, 48 or 64 bytes");
  }
  frame.length = static_cast<std::uint8_t>(length);
  return std::nullopt;
}

/// "_X" after 8 bytes of a classical frame: the raw DLC 9..F it was sent with (candump -8).
Problem read_raw_dlc(Cursor& at, LoggedFrame& frame) noexcept {
  if (at.peek() != '_') return std::nullopt;
  if (frame.type == LoggedFrameType::fd || frame.length != kMaxDataLength) {
    return malformed_at(at.index, "'_' raw DLC is only valid after 8 data bytes of a classical frame");
  }
  const std::uint8_t raw_dlc = hex_value(at.peek(1));
  if (raw_dlc <= kMaxDataLength || raw_dlc > kMaxRawDlc) {
    return malformed_at(at.index + 1, "expected a raw DLC 9 to F after '_'");
  }
  frame.len8_dlc = raw_dlc;
  at.index += 2;
  return std::nullopt;
}

/// Nothing, or " R" / " T" (candump -x, python-can).
Problem read_direction(Cursor& at, FrameDirection& direction) noexcept {
  if (at.at_end()) return std::nullopt;
  if (at.peek() != ' ') return malformed_at(at.index, "unexpected character in the frame");
  const char flag = at.peek(1);
  if ((flag == 'R' || flag == 'T') && at.index + 2 == at.line.size()) {
    direction = flag == 'R' ? FrameDirection::received : FrameDirection::transmitted;
    at.index += 2;
    return std::nullopt;
  }
  return malformed_at(at.index + 1, "unexpected text after the frame (only \" R\" or \" T\" may follow)");
}

/// The first field of `frame` that the format cannot say, if any.
std::optional<CandumpFormatError> unwritable_field(const LoggedFrame& frame) noexcept {
  if (frame.interface_name.empty()) return CandumpFormatError::no_interface_name;
  const bool error = frame.type == LoggedFrameType::error;
  const bool fd = frame.type == LoggedFrameType::fd;
  if (error && frame.extended) return CandumpFormatError::extended_error_frame;
  if (frame.id > ((frame.extended || error) ? kMaxExtendedId : std::uint32_t{kMaxStandardId})) {
    return CandumpFormatError::identifier_out_of_range;
  }
  if (fd ? !is_fd_length(frame.length) : frame.length > kMaxDataLength) return CandumpFormatError::length_out_of_range;
  if (fd ? frame.fd_flags > 15U : frame.fd_flags != 0U) return CandumpFormatError::fd_flags_out_of_range;
  if (frame.len8_dlc != 0U &&
      (fd || frame.length != kMaxDataLength || frame.len8_dlc <= kMaxDataLength || frame.len8_dlc > kMaxRawDlc)) {
    return CandumpFormatError::raw_dlc_out_of_range;
  }
  return std::nullopt;
}

/// Characters of the frame after "ID#" (and before a direction).
std::size_t frame_body_length(const LoggedFrame& frame) noexcept {
  const std::size_t raw_dlc = frame.len8_dlc != 0U ? 2 : 0;
  switch (frame.type) {
    case LoggedFrameType::remote: return 1 + (frame.length != 0U ? 1 : 0) + raw_dlc;
    case LoggedFrameType::fd: return 2 + 2U * frame.length;
    case LoggedFrameType::data:
    case LoggedFrameType::error: break;
  }
  return 2U * frame.length + raw_dlc;
}

}  // namespace

Result<std::string_view, CandumpFormatError> format_candump_log_line(const LoggedFrame& frame, std::span<char> buffer,
                                                                     std::size_t name_width) noexcept {
  if (const auto problem = unwritable_field(frame)) return Failure{*problem};
  if (name_width > kMaxInterfaceNameLength) return Failure{CandumpFormatError::name_width_out_of_range};
  if (frame.timestamp_ns < 0) return Failure{CandumpFormatError::negative_timestamp};

  const std::string_view name = frame.interface_name.view();
  const std::size_t padding = name_width > name.size() ? name_width - name.size() : 0;
  const bool eight_digits = frame.extended || frame.type == LoggedFrameType::error;
  const std::size_t id_digits = eight_digits ? kExtendedIdDigits : kStandardIdDigits;
  const std::size_t direction_length = frame.direction == FrameDirection::unknown ? 0 : 2;
  const std::size_t length = 1 + kSecondsDigits + 1 + kMicrosecondsDigits + 1 + 1 + padding + name.size() + 1 +
                             id_digits + 1 + frame_body_length(frame) + direction_length + 1;
  if (buffer.size() < length) return Failure{CandumpFormatError::buffer_too_small};

  const auto seconds = static_cast<std::uint64_t>(frame.timestamp_ns / kNanosecondsPerSecond);
  const auto microseconds =
      static_cast<std::uint64_t>((frame.timestamp_ns % kNanosecondsPerSecond) / kNanosecondsPerMicrosecond);
  char* out = buffer.data();
  *out++ = '(';
  put_decimal(seconds, kSecondsDigits, out);
  out += kSecondsDigits;
  *out++ = '.';
  put_decimal(microseconds, kMicrosecondsDigits, out);
  out += kMicrosecondsDigits;
  *out++ = ')';
  *out++ = ' ';
  out = std::fill_n(out, padding, ' ');
  out = std::copy(name.begin(), name.end(), out);
  *out++ = ' ';
  put_hex(frame.type == LoggedFrameType::error ? frame.id | kErrorFrameFlag : frame.id, id_digits, out);
  out += id_digits;
  *out++ = '#';
  if (frame.type == LoggedFrameType::remote) {
    *out++ = 'R';
    if (frame.length != 0U) *out++ = kUpperHexDigits[frame.length];
  } else {
    if (frame.type == LoggedFrameType::fd) {
      *out++ = '#';
      *out++ = kUpperHexDigits[frame.fd_flags];
    }
    for (const std::uint8_t byte : frame.payload()) {
      put_hex(byte, 2, out);
      out += 2;
    }
  }
  if (frame.len8_dlc != 0U) {
    *out++ = '_';
    *out++ = kUpperHexDigits[frame.len8_dlc];
  }
  if (frame.direction != FrameDirection::unknown) {
    *out++ = ' ';
    *out++ = frame.direction == FrameDirection::received ? 'R' : 'T';
  }
  *out++ = '\n';
  return std::string_view(buffer.data(), length);
}

Result<CandumpLogWriter, std::string_view> CandumpLogWriter::for_interface(std::string_view interface_name) noexcept {
  if (interface_name.empty()) return Failure{std::string_view{"the interface name is empty"}};
  if (interface_name.size() > kMaxInterfaceNameLength) {
    return Failure{std::string_view{"the interface name is longer than 15 characters"}};
  }
  const std::optional<InterfaceName> name = InterfaceName::from(interface_name);
  if (!name) return Failure{std::string_view{"the interface name contains a space or a control character"}};
  return CandumpLogWriter(*name);
}

Result<std::string_view, CandumpFormatError> CandumpLogWriter::format(const CanFrame& frame,
                                                                      std::span<char> buffer) const noexcept {
  return format_candump_log_line(to_logged_frame(frame, name_), buffer);
}

Result<LoggedFrame, CandumpParseError> parse_candump_log_line(std::string_view line) noexcept {
  while (!line.empty() && is_trailing_blank(line.back())) line.remove_suffix(1);
  if (line.empty()) return Failure{malformed_at(0, "empty line")};

  LoggedFrame frame;
  Cursor at{line};
  if (Problem p = read_timestamp(at, frame.timestamp_ns)) return Failure{*p};
  if (Problem p = read_interface_name(at, frame.interface_name)) return Failure{*p};
  if (Problem p = read_identifier(at, frame)) return Failure{*p};
  const bool error = frame.type == LoggedFrameType::error;
  if (at.peek() == 'R' || at.peek() == 'r') {
    if (error) return Failure{malformed_at(at.index, "error frames have no remote request")};
    frame.type = LoggedFrameType::remote;
    if (Problem p = read_remote_request(at, frame)) return Failure{*p};
  } else {
    if (at.peek() == '#') {
      if (error) return Failure{malformed_at(at.index, "error frames are classical frames, not CAN FD ('##')")};
      frame.type = LoggedFrameType::fd;
      ++at.index;
      if (Problem p = read_fd_flags(at, frame)) return Failure{*p};
    }
    if (Problem p = read_data(at, frame)) return Failure{*p};
    if (Problem p = read_raw_dlc(at, frame)) return Failure{*p};
  }
  if (Problem p = read_direction(at, frame.direction)) return Failure{*p};
  return frame;
}

std::string_view to_string(CandumpFormatError error) noexcept {
  switch (error) {
    case CandumpFormatError::buffer_too_small: return "buffer_too_small";
    case CandumpFormatError::identifier_out_of_range: return "identifier_out_of_range";
    case CandumpFormatError::length_out_of_range: return "length_out_of_range";
    case CandumpFormatError::raw_dlc_out_of_range: return "raw_dlc_out_of_range";
    case CandumpFormatError::fd_flags_out_of_range: return "fd_flags_out_of_range";
    case CandumpFormatError::extended_error_frame: return "extended_error_frame";
    case CandumpFormatError::no_interface_name: return "no_interface_name";
    case CandumpFormatError::name_width_out_of_range: return "name_width_out_of_range";
    case CandumpFormatError::negative_timestamp: return "negative_timestamp";
  }
  return "unknown";
}

std::string describe(const CandumpParseError& error) {
  return "column " + std::to_string(error.column) + ": " + std::string(error.reason);
}

}  // namespace hal::can
