#include "hal/can/candump_log.hpp"

#include <algorithm>
#include <limits>
#include <optional>

namespace hal::can {
namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;
constexpr std::int64_t kNanosecondsPerMicrosecond = 1'000;
constexpr std::size_t kSecondsDigits = 10;  // candump prints "%010lu"
constexpr std::size_t kMicrosecondsDigits = 6;
constexpr std::size_t kStandardIdDigits = 3;
constexpr std::size_t kExtendedIdDigits = 8;
constexpr std::uint32_t kErrorFrameFlag = 0x20000000U;  // CAN_ERR_FLAG
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFU;
constexpr std::string_view kUpperHexDigits = "0123456789ABCDEF";
/// The largest whole second whose every microsecond fits in std::int64_t nanoseconds.
constexpr std::uint64_t kMaxSeconds =
    static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / kNanosecondsPerSecond) - 1U;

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

CandumpParseError malformed_at(std::size_t index, std::string_view reason) noexcept {
  return {CandumpParseError::Kind::malformed, index + 1, reason};
}
CandumpParseError unsupported_at(std::size_t index, std::string_view reason) noexcept {
  return {CandumpParseError::Kind::unsupported_frame, index + 1, reason};
}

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
  ++at.index;
  timestamp_ns = static_cast<std::int64_t>(seconds) * kNanosecondsPerSecond +
                 static_cast<std::int64_t>(microseconds) * kNanosecondsPerMicrosecond;
  return std::nullopt;
}

/// One or more spaces (candump right-aligns names), then the interface name.
Problem read_interface_name(Cursor& at, std::string_view& name) noexcept {
  if (at.at_end()) return malformed_at(at.index, "expected the interface name after the timestamp");
  if (at.peek() != ' ') return malformed_at(at.index, "expected a space after the timestamp");
  while (at.peek() == ' ') ++at.index;
  const std::size_t start = at.index;
  while (!at.at_end() && !ends_name(at.peek())) ++at.index;
  name = at.line.substr(start, at.index - start);
  if (name.empty()) return malformed_at(at.index, "expected the interface name");
  if (name.size() > kMaxInterfaceNameLength) {
    return malformed_at(start, "interface name longer than 15 characters");
  }
  if (at.at_end()) return malformed_at(at.index, "expected the frame (ID#DATA) after the interface name");
  if (at.peek() != ' ') return malformed_at(at.index, "expected a space after the interface name");
  ++at.index;
  return std::nullopt;
}

/// `digits` hex digits → value; the caller has checked that they are there.
std::uint32_t hex_number(std::string_view digits) noexcept {
  std::uint32_t value = 0;
  for (const char c : digits) value = (value << 4U) | hex_value(c);
  return value;
}

/// "ID#" with a 3-digit standard identifier; the other identifier forms are reported.
Problem read_identifier(Cursor& at, CanFrame& frame) noexcept {
  const std::size_t start = at.index;
  std::size_t digits = 0;
  while (is_hex_digit(at.peek(digits))) ++digits;
  const char after = at.peek(digits);
  if (after != '#') {
    if (digits == 0 && (after == '\0' || after == ' ')) return malformed_at(start, "expected the frame (ID#DATA)");
    if (after == '\0' || after == ' ') return malformed_at(start + digits, "expected '#' after the identifier");
    return malformed_at(start + digits, "identifier is not hexadecimal");
  }
  const std::uint32_t value = hex_number(at.line.substr(start, digits));
  if (digits == kExtendedIdDigits) {
    if ((value & kErrorFrameFlag) != 0U) return unsupported_at(start, "error frame (CAN_ERR_FLAG set in the identifier)");
    if (value > kMaxExtendedId) return malformed_at(start, "extended identifier above 1FFFFFFF");
    return unsupported_at(start, "29-bit extended identifier: this bus uses 11-bit identifiers");
  }
  if (digits != kStandardIdDigits) {
    return malformed_at(start, "identifier must have 3 hex digits (standard) or 8 (extended)");
  }
  if (value > kMaxStandardId) return malformed_at(start, "standard identifier above 7FF");
  frame.id = static_cast<std::uint16_t>(value);
  at.index += digits + 1;  // the digits and '#'
  return std::nullopt;
}

/// After "R": an optional length digit 0..8, and after 8 an optional "_" raw DLC 9..F.
Problem read_remote_request(Cursor& at, CanFrame& frame) noexcept {
  ++at.index;  // 'R' or 'r'
  if (at.at_end() || at.peek() == ' ') return std::nullopt;
  const std::uint8_t length = hex_value(at.peek());
  if (length > kMaxDataLength) return malformed_at(at.index, "expected the remote request's length, 0 to 8");
  frame.dlc = length;
  ++at.index;
  return std::nullopt;
}

/// Data bytes, pairs of hex digits, optionally separated by '.'.
Problem read_data(Cursor& at, CanFrame& frame) noexcept {
  std::uint8_t length = 0;
  while (!at.at_end() && at.peek() != ' ' && at.peek() != '_') {
    if (at.peek() == '.' && length > 0 && is_hex_digit(at.peek(1))) ++at.index;
    const std::uint8_t high = hex_value(at.peek());
    if (high > 15) return malformed_at(at.index, "data must be pairs of hex digits");
    const std::uint8_t low = hex_value(at.peek(1));
    if (low > 15) {
      return (at.peek(1) == '\0' || at.peek(1) == ' ' || at.peek(1) == '_')
                 ? malformed_at(at.index, "odd number of hex digits in the data")
                 : malformed_at(at.index + 1, "data must be pairs of hex digits");
    }
    if (length == kMaxDataLength) {
      return malformed_at(at.index, "more than 8 data bytes (CAN FD frames are written ID##FLAGSDATA)");
    }
    frame.data[length] = static_cast<std::uint8_t>((high << 4U) | low);
    ++length;
    at.index += 2;
  }
  frame.dlc = length;
  return std::nullopt;
}

/// "_X" after 8 bytes: the raw DLC 9..F a classical 8-byte frame may carry (can-utils prints
/// it; the payload is still 8 bytes, so it changes nothing here).
Problem read_raw_dlc(Cursor& at, const CanFrame& frame) noexcept {
  if (at.peek() != '_') return std::nullopt;
  if (frame.dlc != kMaxDataLength) return malformed_at(at.index, "'_' raw DLC is only valid after 8 data bytes");
  const std::uint8_t raw_dlc = hex_value(at.peek(1));
  if (raw_dlc < 9 || raw_dlc > 15) return malformed_at(at.index + 1, "expected a raw DLC 9 to F after '_'");
  at.index += 2;
  return std::nullopt;
}

/// Nothing, or " R" / " T" from candump -x.
Problem read_direction(Cursor& at, CandumpDirection& direction) noexcept {
  if (at.at_end()) return std::nullopt;
  if (at.peek() != ' ') return malformed_at(at.index, "unexpected character in the frame");
  const char flag = at.peek(1);
  if ((flag == 'R' || flag == 'T') && at.index + 2 == at.line.size()) {
    direction = flag == 'R' ? CandumpDirection::received : CandumpDirection::transmitted;
    at.index += 2;
    return std::nullopt;
  }
  return malformed_at(at.index + 1, "unexpected text after the frame (only \" R\" or \" T\" may follow)");
}

}  // namespace

Result<CandumpLogWriter, std::string_view> CandumpLogWriter::for_interface(std::string_view interface_name) noexcept {
  if (interface_name.empty()) return Failure{std::string_view{"the interface name is empty"}};
  if (interface_name.size() > kMaxInterfaceNameLength) {
    return Failure{std::string_view{"the interface name is longer than 15 characters"}};
  }
  for (const char c : interface_name) {
    if (ends_name(c)) return Failure{std::string_view{"the interface name contains a space or a control character"}};
  }
  CandumpLogWriter writer;
  std::copy(interface_name.begin(), interface_name.end(), writer.name_.begin());
  writer.name_length_ = interface_name.size();
  return writer;
}

Result<std::string_view, CandumpFormatError> CandumpLogWriter::format(const CanFrame& frame,
                                                                     std::span<char> buffer) const noexcept {
  if (!frame.is_valid()) return Failure{CandumpFormatError::invalid_frame};
  if (frame.timestamp_ns < 0) return Failure{CandumpFormatError::negative_timestamp};
  const std::size_t length = 1 + kSecondsDigits + 1 + kMicrosecondsDigits + 1 + 1 + name_length_ + 1 +
                             kStandardIdDigits + 1 + 2U * frame.dlc + 1;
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
  out = std::copy_n(name_.begin(), name_length_, out);
  *out++ = ' ';
  put_hex(frame.id, kStandardIdDigits, out);
  out += kStandardIdDigits;
  *out++ = '#';
  for (const std::uint8_t byte : frame.payload()) {
    put_hex(byte, 2, out);
    out += 2;
  }
  *out++ = '\n';
  return std::string_view(buffer.data(), length);
}

Result<CandumpLogEntry, CandumpParseError> parse_candump_log_line(std::string_view line) noexcept {
  while (!line.empty() && is_trailing_blank(line.back())) line.remove_suffix(1);
  if (line.empty()) return Failure{malformed_at(0, "empty line")};

  CandumpLogEntry entry;
  Cursor at{line};
  if (Problem p = read_timestamp(at, entry.frame.timestamp_ns)) return Failure{*p};
  if (Problem p = read_interface_name(at, entry.interface_name)) return Failure{*p};
  if (Problem p = read_identifier(at, entry.frame)) return Failure{*p};
  if (at.peek() == '#') return Failure{unsupported_at(at.index, "CAN FD frame ('##'): this bus is classical CAN")};
  if (at.peek() == 'R' || at.peek() == 'r') {
    entry.remote_request = true;
    if (Problem p = read_remote_request(at, entry.frame)) return Failure{*p};
  } else {
    if (Problem p = read_data(at, entry.frame)) return Failure{*p};
  }
  if (Problem p = read_raw_dlc(at, entry.frame)) return Failure{*p};
  if (Problem p = read_direction(at, entry.direction)) return Failure{*p};
  return entry;
}

std::string_view to_string(CandumpFormatError error) noexcept {
  switch (error) {
    case CandumpFormatError::buffer_too_small: return "buffer_too_small";
    case CandumpFormatError::invalid_frame: return "invalid_frame";
    case CandumpFormatError::negative_timestamp: return "negative_timestamp";
  }
  return "unknown";
}

std::string_view to_string(CandumpParseError::Kind kind) noexcept {
  switch (kind) {
    case CandumpParseError::Kind::malformed: return "malformed";
    case CandumpParseError::Kind::unsupported_frame: return "unsupported_frame";
  }
  return "unknown";
}

std::string describe(const CandumpParseError& error) {
  std::string text = "column " + std::to_string(error.column) + ": ";
  if (error.kind == CandumpParseError::Kind::unsupported_frame) text += "unsupported frame: ";
  text += error.reason;
  return text;
}

}  // namespace hal::can
