// The candump log format: every kind of frame can-utils and python-can write (classical
// standard and extended data, remote requests, error frames, CAN FD, raw DLCs, directions,
// right-aligned names) is read to the fields worked out by hand below and written back to the
// same line; real-world variants are understood; every malformed form is refused with its
// column and reason. Expected lines are written out by hand from the format (can-utils
// candump.c "(%010lu.%06lu) %*s %s%s", lib.c sprint_canframe: "%03X#" / "%08X#", "%02X" per
// byte, "R%X", "##%X", "_%X"; python-can's CanutilsLogWriter "(%f)").
#include <array>
#include <cstdint>
#include <gtest/gtest.h>
#include <initializer_list>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can/candump_log.hpp"
#include "hal/os/allocation_counter.hpp"

namespace hal::can {

void PrintTo(CandumpFormatError error, std::ostream* out) { *out << to_string(error); }

void PrintTo(const LoggedFrame& frame, std::ostream* out) {
  *out << "{" << to_string(frame.type) << (frame.extended ? " extended" : "") << " id 0x" << std::hex << frame.id
       << std::dec << " length " << int{frame.length} << " len8_dlc " << int{frame.len8_dlc} << " fd_flags "
       << int{frame.fd_flags} << " data";
  for (const std::uint8_t byte : frame.data) *out << ' ' << std::hex << int{byte} << std::dec;
  *out << " t " << frame.timestamp_ns << " ns iface '" << frame.interface_name.view() << "' direction "
       << static_cast<int>(frame.direction) << "}";
}

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kMicrosecond = 1'000;

InterfaceName iface(std::string_view name) { return InterfaceName::from(name).value(); }

/// A frame with the fields given; everything else as the reader leaves it (zero, unknown).
LoggedFrame logged(LoggedFrameType type, bool extended, std::uint32_t id, std::vector<std::uint8_t> bytes,
                   std::int64_t timestamp_ns, std::string_view interface_name = "vcan0") {
  LoggedFrame frame;
  frame.type = type;
  frame.extended = extended;
  frame.id = id;
  frame.length = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) frame.data[i] = bytes[i];
  frame.timestamp_ns = timestamp_ns;
  frame.interface_name = iface(interface_name);
  return frame;
}

LoggedFrame remote(bool extended, std::uint32_t id, std::uint8_t length, std::int64_t timestamp_ns) {
  LoggedFrame frame = logged(LoggedFrameType::remote, extended, id, {}, timestamp_ns);
  frame.length = length;
  return frame;
}

LoggedFrame with_direction(LoggedFrame frame, FrameDirection direction) {
  frame.direction = direction;
  return frame;
}

LoggedFrame with_raw_dlc(LoggedFrame frame, std::uint8_t len8_dlc) {
  frame.len8_dlc = len8_dlc;
  return frame;
}

LoggedFrame fd(bool extended, std::uint32_t id, std::uint8_t flags, std::vector<std::uint8_t> bytes,
               std::int64_t timestamp_ns) {
  LoggedFrame frame = logged(LoggedFrameType::fd, extended, id, std::move(bytes), timestamp_ns);
  frame.fd_flags = flags;
  return frame;
}

std::vector<std::uint8_t> counting_bytes(std::size_t count) {
  std::vector<std::uint8_t> bytes(count);
  for (std::size_t i = 0; i < count; ++i) bytes[i] = static_cast<std::uint8_t>(i);
  return bytes;
}

/// "000102…" for counting_bytes(count), written out digit by digit from the byte values.
std::string counting_hex(std::size_t count) {
  std::string text;
  for (std::size_t i = 0; i < count; ++i) {
    text += "0123456789ABCDEF"[i / 16];
    text += "0123456789ABCDEF"[i % 16];
  }
  return text;
}

/// The ctest name of a parameterised case: its `name` field.
template <typename Case>
std::string case_name(const ::testing::TestParamInfo<Case>& case_info) {
  return case_info.param.name;
}

std::string format_line(const LoggedFrame& frame, std::size_t name_width = 0) {
  CandumpLineBuffer buffer{};
  const auto line = format_candump_log_line(frame, buffer, name_width);
  EXPECT_TRUE(line.has_value()) << (line ? "" : to_string(line.error()));
  return line ? std::string(*line) : std::string();
}

// ---------------------------------------------------------------------------------------------
// Every kind of frame: the line decodes to the hand-computed fields, the fields write the same
// line, and reading then writing gives the line back.

struct CanonicalLine {
  std::string name;
  std::string line;
  LoggedFrame frame;
  std::size_t name_width = 0;
};

/// What ctest and failure messages show for a case: the line, escaped ("\r\n" stays visible).
void PrintTo(const CanonicalLine& c, std::ostream* out) { *out << ::testing::PrintToString(c.line); }

std::vector<CanonicalLine> canonical_lines() {
  const std::int64_t t0 = 1'700'000'000 * kSecond;
  return {
      {"StandardData", "(1700000000.000000) vcan0 123#DEADBEEF",
       logged(LoggedFrameType::data, false, 0x123, {0xDE, 0xAD, 0xBE, 0xEF}, t0)},
      {"StandardNoData", "(0000000000.000001) can0 000#",
       logged(LoggedFrameType::data, false, 0x000, {}, 1000, "can0")},
      {"StandardEightBytesWithRawDlc", "(1700000000.250000) vcan0 7FF#0011223344556677_F",
       with_raw_dlc(logged(LoggedFrameType::data, false, 0x7FF, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77},
                           t0 + 250'000 * kMicrosecond),
                    0xF)},
      {"ExtendedData", "(1700000001.000000) vcan0 1ABCDE12#C0FFEE",
       logged(LoggedFrameType::data, true, 0x1ABCDE12, {0xC0, 0xFF, 0xEE}, t0 + kSecond)},
      {"ExtendedLowIdentifierKeepsEightDigits", "(1700000001.000001) vcan0 00000001#",
       logged(LoggedFrameType::data, true, 0x1, {}, t0 + kSecond + kMicrosecond)},
      {"RemoteWithoutLength", "(1700000002.000000) vcan0 123#R", remote(false, 0x123, 0, t0 + 2 * kSecond)},
      {"RemoteWithLength", "(1700000002.000000) vcan0 123#R4", remote(false, 0x123, 4, t0 + 2 * kSecond)},
      {"RemoteWithRawDlc", "(1700000002.000000) vcan0 123#R8_9",
       with_raw_dlc(remote(false, 0x123, 8, t0 + 2 * kSecond), 9)},
      {"ExtendedRemote", "(1700000002.000000) vcan0 1FFFFFFF#R8", remote(true, 0x1FFFFFFF, 8, t0 + 2 * kSecond)},
      {"ErrorFrameBusError", "(1700000003.000000) vcan0 20000080#0000000000000000",
       logged(LoggedFrameType::error, false, 0x080, {0, 0, 0, 0, 0, 0, 0, 0}, t0 + 3 * kSecond)},
      {"ErrorFrameWithoutDataAsPythonCanWritesIt", "(1700000003.000000) vcan0 20000080#",
       logged(LoggedFrameType::error, false, 0x080, {}, t0 + 3 * kSecond)},
      {"ErrorFrameControllerAndCounters", "(1700000003.000000) vcan0 20000204#0004000000000A14",
       logged(LoggedFrameType::error, false, 0x204, {0x00, 0x04, 0, 0, 0, 0, 0x0A, 0x14}, t0 + 3 * kSecond)},
      {"FdWithBitRateSwitch", "(1700000004.000000) vcan0 123##1AABB",
       fd(false, 0x123, 1, {0xAA, 0xBB}, t0 + 4 * kSecond)},
      {"FdWithoutData", "(1700000004.000000) vcan0 123##0", fd(false, 0x123, 0, {}, t0 + 4 * kSecond)},
      {"FdTwelveBytesFdfAndBrs", "(1700000004.000000) vcan0 7FF##500112233445566778899AABB",
       fd(false, 0x7FF, 5, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x99, 0xAA, 0xBB}, t0 + 4 * kSecond)},
      {"FdSixtyFourBytesExtendedEsi", "(1700000004.000000) vcan0 1ABCDE12##2" + counting_hex(64),
       fd(true, 0x1ABCDE12, 2, counting_bytes(64), t0 + 4 * kSecond)},
      {"Received", "(1700000005.000000) vcan0 123#DEADBEEF R",
       with_direction(logged(LoggedFrameType::data, false, 0x123, {0xDE, 0xAD, 0xBE, 0xEF}, t0 + 5 * kSecond),
                      FrameDirection::received)},
      {"TransmittedRemote", "(1700000005.000000) vcan0 123#R T",
       with_direction(remote(false, 0x123, 0, t0 + 5 * kSecond), FrameDirection::transmitted)},
      {"TransmittedFd", "(1700000005.000000) vcan0 123##3AA T",
       with_direction(fd(false, 0x123, 3, {0xAA}, t0 + 5 * kSecond), FrameDirection::transmitted)},
      {"RightAlignedNameOfSeveralInterfaces", "(1700000006.000000)  can0 456#00 T",
       with_direction(logged(LoggedFrameType::data, false, 0x456, {0x00}, t0 + 6 * kSecond, "can0"),
                      FrameDirection::transmitted),
       5},
      {"LatestRepresentableTime", "(9223372036.854775) vcan0 100#",
       logged(LoggedFrameType::data, false, 0x100, {}, 9'223'372'036'854'775'000)},
  };
}

class CandumpCanonicalLine : public ::testing::TestWithParam<CanonicalLine> {};

TEST_P(CandumpCanonicalLine, DecodesToTheHandComputedFields) {
  const auto parsed = parse_candump_log_line(GetParam().line);
  ASSERT_TRUE(parsed.has_value()) << GetParam().line << " -> " << describe(parsed.error());
  EXPECT_EQ(*parsed, GetParam().frame) << GetParam().line;
}

TEST_P(CandumpCanonicalLine, TheFieldsWriteExactlyThisLine) {
  EXPECT_EQ(format_line(GetParam().frame, GetParam().name_width), GetParam().line + "\n");
}

TEST_P(CandumpCanonicalLine, ReadingThenWritingGivesTheLineBack) {
  const auto parsed = parse_candump_log_line(GetParam().line + "\n");
  ASSERT_TRUE(parsed.has_value()) << describe(parsed.error());
  EXPECT_EQ(format_line(*parsed, GetParam().name_width), GetParam().line + "\n");
}

INSTANTIATE_TEST_SUITE_P(EveryKind, CandumpCanonicalLine, ::testing::ValuesIn(canonical_lines()),
                         case_name<CanonicalLine>);

// ---------------------------------------------------------------------------------------------
// Lines that are not candump's canonical text but that can-utils or python-can write or accept.

struct LenientLine {
  std::string name;
  std::string line;
  LoggedFrame frame;
  std::string canonical;  ///< what the writer makes of it
};

void PrintTo(const LenientLine& c, std::ostream* out) { *out << ::testing::PrintToString(c.line); }

std::vector<LenientLine> lenient_lines() {
  return {
      {"LowerCaseAndDotSeparators", "(0000000005.000000) vcan0 7ff#de.ad.be.ef",
       logged(LoggedFrameType::data, false, 0x7FF, {0xDE, 0xAD, 0xBE, 0xEF}, 5 * kSecond),
       "(0000000005.000000) vcan0 7FF#DEADBEEF\n"},
      {"PythonCanUnpaddedSeconds", "(5.000000) can0 123#11 R",
       with_direction(logged(LoggedFrameType::data, false, 0x123, {0x11}, 5 * kSecond, "can0"),
                      FrameDirection::received),
       "(0000000005.000000) can0 123#11 R\n"},
      {"PythonCanRemoteWithDirection", "(0.500000) vcan0 1ABCDE12#R T",
       with_direction(remote(true, 0x1ABCDE12, 0, kSecond / 2), FrameDirection::transmitted),
       "(0000000000.500000) vcan0 1ABCDE12#R T\n"},
      {"WindowsLineEnd", "(1.000001) vcan0 000# R\r\n",
       with_direction(logged(LoggedFrameType::data, false, 0x000, {}, kSecond + kMicrosecond),
                      FrameDirection::received),
       "(0000000001.000001) vcan0 000# R\n"},
      {"FdWithSeparatorsAfterTheFlags", "(1.000000) vcan0 123##1.AA.BB", fd(false, 0x123, 1, {0xAA, 0xBB}, kSecond),
       "(0000000001.000000) vcan0 123##1AABB\n"},
      {"LowerCaseRemoteWithZeroLength", "(1.000000) vcan0 123#r0", remote(false, 0x123, 0, kSecond),
       "(0000000001.000000) vcan0 123#R\n"},
      {"LowerCaseRawDlc", "(1.000000) vcan0 123#1122334455667788_c",
       with_raw_dlc(
           logged(LoggedFrameType::data, false, 0x123, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}, kSecond), 0xC),
       "(0000000001.000000) vcan0 123#1122334455667788_C\n"},
      {"ErrorFrameWithTheTopClassBit", "(1.000000) vcan0 30000001#",
       logged(LoggedFrameType::error, false, 0x10000001, {}, kSecond), "(0000000001.000000) vcan0 30000001#\n"},
  };
}

class CandumpLenientLine : public ::testing::TestWithParam<LenientLine> {};

TEST_P(CandumpLenientLine, IsReadAndWrittenCanonically) {
  const auto parsed = parse_candump_log_line(GetParam().line);
  ASSERT_TRUE(parsed.has_value()) << GetParam().line << " -> " << describe(parsed.error());
  EXPECT_EQ(*parsed, GetParam().frame);
  EXPECT_EQ(format_line(*parsed), GetParam().canonical);
}

INSTANTIATE_TEST_SUITE_P(WhatCanUtilsAndPythonCanAccept, CandumpLenientLine, ::testing::ValuesIn(lenient_lines()),
                         case_name<LenientLine>);

// ---------------------------------------------------------------------------------------------
// Malformed lines: refused with the column and the reason.

struct RefusedLine {
  std::string name;
  std::string line;
  std::size_t column;
  std::string_view reason_contains;
};

void PrintTo(const RefusedLine& c, std::ostream* out) { *out << ::testing::PrintToString(c.line); }

// Columns are 1-based and counted by hand; "(1700000000.000000) vcan0 " is 26 characters,
// so the frame starts in column 27.
std::vector<RefusedLine> refused_lines() {
  const std::string at = "(1700000000.000000) vcan0 ";
  return {
      {"Empty", "", 1, "empty"},
      {"OnlyBlanks", " \r\n", 1, "empty"},
      {"NoOpeningParenthesis", "1700000000.000000 vcan0 123#00", 1, "'('"},
      {"NoSeconds", "().000000) vcan0 123#00", 2, "seconds"},
      {"CommaForPoint", "(1700000000,000000) vcan0 123#00", 12, "'.'"},
      {"FiveDigitsOfMicroseconds", "(1700000000.00000) vcan0 123#00", 18, "6 digits"},
      {"SevenDigitsOfMicroseconds", "(1700000000.0000000) vcan0 123#00", 19, "exactly 6"},
      {"NoClosingParenthesis", "(1700000000.000000 vcan0 123#00", 19, "')'"},
      {"SecondsBeyondInt64Nanoseconds", "(99999999999.000000) vcan0 123#00", 2, "out of range"},
      {"FirstSecondBeyondInt64Nanoseconds", "(9223372037.000000) vcan0 123#00", 2, "out of range"},
      {"MicrosecondBeyondInt64Nanoseconds", "(9223372036.854776) vcan0 123#00", 2, "out of range"},
      {"NoSpaceAfterTimestamp", "(1700000000.000000)vcan0 123#00", 20, "space after the timestamp"},
      {"TabAfterTimestamp", "(1700000000.000000)\tvcan0 123#00", 20, "space after the timestamp"},
      {"NoInterfaceName", "(1700000000.000000) ", 20, "interface name"},
      {"InterfaceNameTooLong", "(1700000000.000000) sixteen_chars_16 123#00", 21, "longer than 15"},
      {"NoFrame", "(1700000000.000000) vcan0", 26, "the frame (ID#DATA)"},
      {"NoHash", at + "123", 30, "'#'"},
      {"TwoDigitIdentifier", at + "12#00", 27, "3 hex digits"},
      {"FiveDigitIdentifierOfCanXl", at + "12345#00", 27, "CAN XL"},
      {"IdentifierNotHex", at + "1G3#00", 28, "not hexadecimal"},
      {"StandardIdentifierAbove7FF", at + "800#00", 27, "above 7FF"},
      {"EightDigitsWithFlagBitsAboveTheErrorFlag", at + "C0000000#00", 27, "above 1FFFFFFF"},
      {"EightDigitsWithEffAndErrorFlag", at + "E0000000#", 27, "above 1FFFFFFF"},
      {"OddNumberOfDigits", at + "123#ABC", 33, "odd number"},
      {"DataNotHex", at + "123#0X", 32, "pairs of hex"},
      {"DotBeforeTheFirstClassicalByte", at + "123#.11", 31, "pairs of hex"},
      {"TrailingDot", at + "123#11.", 33, "pairs of hex"},
      {"NineClassicalBytes", at + "123#001122334455667788", 47, "more than 8"},
      {"RawDlcAfterTwoBytes", at + "123#0011_9", 35, "after 8 data bytes"},
      {"RawDlcEight", at + "123#1122334455667788_8", 48, "raw DLC 9 to F"},
      {"RawDlcMissing", at + "123#1122334455667788_", 48, "raw DLC 9 to F"},
      {"RemoteLengthNine", at + "123#R9", 32, "0 to 8"},
      {"RemoteRawDlcAfterLengthFour", at + "123#R4_9", 33, "remote length 8"},
      {"RemoteRawDlcMissing", at + "123#R8_", 34, "raw DLC 9 to F"},
      {"RemoteRawDlcSeven", at + "123#R8_7", 34, "raw DLC 9 to F"},
      {"RemoteFollowedByText", at + "123#R4x", 33, "unexpected character"},
      {"ErrorFrameRemote", at + "20000080#R", 36, "no remote request"},
      {"ErrorFrameFd", at + "20000080##100", 36, "not CAN FD"},
      {"FdWithoutFlags", at + "123##", 32, "CAN FD flags"},
      {"FdFlagsNotHex", at + "123##G0", 32, "CAN FD flags"},
      {"FdOddNumberOfDigits", at + "123##1ABC", 35, "odd number"},
      {"FdNineBytesIsNoFdLength", at + "123##1" + counting_hex(9), 33, "CAN FD data must be"},
      {"FdSixtyFiveBytes", at + "123##1" + counting_hex(64) + "40", 33 + 128, "more than 64"},
      {"FdRawDlc", at + "123##1" + counting_hex(8) + "_9", 49, "of a classical frame"},
      {"UnknownFlagAfterFrame", at + "123#00 X", 34, "after the frame"},
      {"LowerCaseDirection", at + "123#00 r", 34, "after the frame"},
      {"TwoSpacesBeforeDirection", at + "123#00  R", 34, "after the frame"},
      {"TextAfterDirection", at + "123#00 R extra", 34, "after the frame"},
  };
}

class CandumpLogRefuses : public ::testing::TestWithParam<RefusedLine> {};

TEST_P(CandumpLogRefuses, NamingTheColumnAndTheReason) {
  const RefusedLine& expected = GetParam();
  const auto parsed = parse_candump_log_line(expected.line);
  ASSERT_FALSE(parsed.has_value()) << "accepted: " << expected.line;
  const CandumpParseError& error = parsed.error();
  EXPECT_EQ(error.column, expected.column) << expected.line << " -> " << describe(error);
  EXPECT_NE(error.reason.find(expected.reason_contains), std::string_view::npos)
      << expected.line << " -> " << describe(error);
}

INSTANTIATE_TEST_SUITE_P(Malformed, CandumpLogRefuses, ::testing::ValuesIn(refused_lines()), case_name<RefusedLine>);

TEST(CandumpLog, DescribeSaysWhereAndWhy) {
  const auto parsed = parse_candump_log_line("(1700000000.00000) vcan0 123#00");
  ASSERT_FALSE(parsed.has_value());
  EXPECT_EQ(describe(parsed.error()), "column 18: expected 6 digits of microseconds");
}

// ---------------------------------------------------------------------------------------------
// The writer: the longest line, and every field it cannot say.

TEST(CandumpLogLine, TheLongestLineFitsTheDocumentedBufferExactly) {
  LoggedFrame longest = fd(true, 0x1FFFFFFF, 0xF, std::vector<std::uint8_t>(64, 0xFF), 9'223'372'036'854'775'807);
  longest.interface_name = iface("fifteen_chars15");
  longest.direction = FrameDirection::transmitted;
  const std::string line = format_line(longest, 15);
  EXPECT_EQ(line, "(9223372036.854775) fifteen_chars15 1FFFFFFF##F" + std::string(128, 'F') + " T\n");
  EXPECT_EQ(line.size(), kMaxCandumpLineLength);
  std::array<char, kMaxCandumpLineLength - 1> short_buffer{};
  const auto refused = format_candump_log_line(longest, short_buffer, 15);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error(), CandumpFormatError::buffer_too_small);
}

struct UnwritableFrame {
  std::string name;
  LoggedFrame frame;
  CandumpFormatError error;
};

void PrintTo(const UnwritableFrame& c, std::ostream* out) { *out << "expects " << to_string(c.error); }

std::vector<UnwritableFrame> unwritable_frames() {
  const auto base = [] { return logged(LoggedFrameType::data, false, 0x123, {1, 2, 3, 4, 5, 6, 7, 8}, kSecond); };
  std::vector<UnwritableFrame> cases;
  const auto add = [&](std::string name, auto change, CandumpFormatError error) {
    LoggedFrame frame = base();
    change(frame);
    cases.push_back({std::move(name), frame, error});
  };
  using E = CandumpFormatError;
  add(
      "NoInterfaceName", [](LoggedFrame& f) { f.interface_name = InterfaceName{}; }, E::no_interface_name);
  add(
      "StandardIdentifier800", [](LoggedFrame& f) { f.id = 0x800; }, E::identifier_out_of_range);
  add(
      "ExtendedIdentifier20000000",
      [](LoggedFrame& f) {
        f.extended = true;
        f.id = 0x20000000;
      },
      E::identifier_out_of_range);
  add(
      "ErrorClassesAbove1FFFFFFF",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::error;
        f.id = 0x20000000;
      },
      E::identifier_out_of_range);
  add(
      "ExtendedErrorFrame",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::error;
        f.extended = true;
      },
      E::extended_error_frame);
  add(
      "NineClassicalBytes", [](LoggedFrame& f) { f.length = 9; }, E::length_out_of_range);
  add(
      "RemoteLengthNine",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::remote;
        f.length = 9;
      },
      E::length_out_of_range);
  add(
      "ErrorFrameNineBytes",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::error;
        f.length = 9;
      },
      E::length_out_of_range);
  add(
      "FdThirteenBytes",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::fd;
        f.length = 13;
      },
      E::length_out_of_range);
  add(
      "FdSixtyFiveBytes",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::fd;
        f.length = 65;
      },
      E::length_out_of_range);
  add(
      "FdFlagsSixteen",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::fd;
        f.fd_flags = 16;
      },
      E::fd_flags_out_of_range);
  add(
      "FdFlagsOnClassicalFrame", [](LoggedFrame& f) { f.fd_flags = 1; }, E::fd_flags_out_of_range);
  add(
      "RawDlcEight", [](LoggedFrame& f) { f.len8_dlc = 8; }, E::raw_dlc_out_of_range);
  add(
      "RawDlcSixteen", [](LoggedFrame& f) { f.len8_dlc = 16; }, E::raw_dlc_out_of_range);
  add(
      "RawDlcOnSevenBytes",
      [](LoggedFrame& f) {
        f.length = 7;
        f.len8_dlc = 9;
      },
      E::raw_dlc_out_of_range);
  add(
      "RawDlcOnFd",
      [](LoggedFrame& f) {
        f.type = LoggedFrameType::fd;
        f.len8_dlc = 9;
      },
      E::raw_dlc_out_of_range);
  add(
      "NegativeTimestamp", [](LoggedFrame& f) { f.timestamp_ns = -1; }, E::negative_timestamp);
  return cases;
}

class CandumpLogLineRefuses : public ::testing::TestWithParam<UnwritableFrame> {};

TEST_P(CandumpLogLineRefuses, NamingTheField) {
  CandumpLineBuffer buffer{};
  const auto line = format_candump_log_line(GetParam().frame, buffer);
  ASSERT_FALSE(line.has_value()) << "written: " << *line;
  EXPECT_EQ(line.error(), GetParam().error);
}

INSTANTIATE_TEST_SUITE_P(WhatTheFormatCannotSay, CandumpLogLineRefuses, ::testing::ValuesIn(unwritable_frames()),
                         case_name<UnwritableFrame>);

TEST(CandumpLogLine, RefusesANameWidthBeyondTheLongestName) {
  CandumpLineBuffer buffer{};
  const LoggedFrame frame = logged(LoggedFrameType::data, false, 0x123, {}, 0);
  EXPECT_TRUE(format_candump_log_line(frame, buffer, 15).has_value());
  EXPECT_EQ(format_candump_log_line(frame, buffer, 16).error(), CandumpFormatError::name_width_out_of_range);
}

// ---------------------------------------------------------------------------------------------
// The classical writer of one interface (what excavator-bus-recorder writes) and the
// conversions between LoggedFrame and CanFrame.

CanFrame frame_at(std::int64_t timestamp_ns, std::uint16_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame frame = make_frame(id, std::span<const std::uint8_t>(bytes.begin(), bytes.size()));
  frame.timestamp_ns = timestamp_ns;
  return frame;
}

CandumpLogWriter writer_for(std::string_view name) { return CandumpLogWriter::for_interface(name).value(); }

std::string format_line(const CandumpLogWriter& writer, const CanFrame& frame) {
  CandumpLogWriter::LineBuffer buffer{};
  const auto line = writer.format(frame, buffer);
  EXPECT_TRUE(line.has_value()) << (line ? "" : to_string(line.error()));
  return line ? std::string(*line) : std::string();
}

TEST(CandumpLogWriter, WritesTheFormatsExampleLine) {
  EXPECT_EQ(format_line(writer_for("vcan0"), frame_at(1'700'000'000'000'000'000, 0x123, {0xDE, 0xAD, 0xBE, 0xEF})),
            "(1700000000.000000) vcan0 123#DEADBEEF\n");
}

TEST(CandumpLogWriter, PadsIdentifiersAndSecondsAndTruncatesToMicroseconds) {
  const CandumpLogWriter writer = writer_for("can0");
  EXPECT_EQ(format_line(writer, frame_at(0, 0x001, {})), "(0000000000.000000) can0 001#\n");
  EXPECT_EQ(format_line(writer, frame_at(1'234'567'890'123'456'789, 0x7FF, {0x00, 0x0A, 0xF0})),
            "(1234567890.123456) can0 7FF#000AF0\n")
      << "789 ns are below the format's resolution and are cut, as the kernel does for candump";
  EXPECT_EQ(format_line(writer, frame_at(999, 0x05A, {1, 2, 3, 4, 5, 6, 7, 8})),
            "(0000000000.000000) can0 05A#0102030405060708\n");
  EXPECT_EQ(format_line(writer, frame_at(9'223'372'036'854'775'807, 0x100, {})), "(9223372036.854775) can0 100#\n")
      << "the latest representable time still has 10 digits of seconds";
}

TEST(CandumpLogWriter, TheLongestLineFitsTheDocumentedBufferExactly) {
  const CandumpLogWriter writer = writer_for("fifteen_chars15");
  const std::string line = format_line(writer, frame_at(1, 0x7FF, {1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(line.size(), CandumpLogWriter::kMaxLineLength);
  std::array<char, CandumpLogWriter::kMaxLineLength - 1> short_buffer{};
  const auto refused = writer.format(frame_at(1, 0x7FF, {1, 2, 3, 4, 5, 6, 7, 8}), short_buffer);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error(), CandumpFormatError::buffer_too_small);
}

TEST(CandumpLogWriter, RefusesWhatTheFormatCannotSay) {
  const CandumpLogWriter writer = writer_for("vcan0");
  CandumpLogWriter::LineBuffer buffer{};
  CanFrame invalid = frame_at(0, 0x100, {});
  invalid.id = 0x800;
  EXPECT_EQ(writer.format(invalid, buffer).error(), CandumpFormatError::identifier_out_of_range);
  invalid = frame_at(0, 0x100, {});
  invalid.dlc = 9;
  EXPECT_EQ(writer.format(invalid, buffer).error(), CandumpFormatError::length_out_of_range);
  EXPECT_EQ(writer.format(frame_at(-1, 0x100, {}), buffer).error(), CandumpFormatError::negative_timestamp);
  EXPECT_FALSE(CandumpLogWriter::for_interface("").has_value());
  EXPECT_FALSE(CandumpLogWriter::for_interface("sixteen_chars_16").has_value());
  EXPECT_FALSE(CandumpLogWriter::for_interface("vcan 0").has_value());
  EXPECT_FALSE(CandumpLogWriter::for_interface("vcan\n").has_value());
}

TEST(CandumpLog, EveryClassicalLengthAndIdentifierSurvivesTheRoundTrip) {
  const CandumpLogWriter writer = writer_for("vcan0");
  int lines = 0;
  for (const std::uint16_t id : std::array<std::uint16_t, 7>{0x000, 0x001, 0x0FF, 0x100, 0x123, 0x7FE, 0x7FF}) {
    for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
      CanFrame sent;
      sent.id = id;
      sent.dlc = dlc;
      for (std::uint8_t i = 0; i < dlc; ++i) sent.data[i] = static_cast<std::uint8_t>(0x0F + 0x1D * (i + id));
      sent.timestamp_ns = 1'700'000'123'456'789'000 + static_cast<std::int64_t>(id) * 1000 + dlc;
      const std::string line = format_line(writer, sent);
      const auto parsed = parse_candump_log_line(line);
      ASSERT_TRUE(parsed.has_value()) << line << describe(parsed.error());
      const std::optional<CanFrame> back = to_can_frame(*parsed);
      ASSERT_TRUE(back.has_value()) << line;
      EXPECT_TRUE(carry_same_message(*back, sent)) << line;
      EXPECT_EQ(back->timestamp_ns, sent.timestamp_ns - sent.timestamp_ns % 1000) << line;
      EXPECT_EQ(parsed->interface_name.view(), "vcan0");
      EXPECT_EQ(parsed->direction, FrameDirection::unknown);
      ++lines;
    }
  }
  EXPECT_EQ(lines, 63);
}

TEST(LoggedFrame, OnlyAClassicalStandardDataFrameIsACanFrame) {
  const LoggedFrame data = logged(LoggedFrameType::data, false, 0x123, {0xDE, 0xAD}, 42);
  const std::optional<CanFrame> can = to_can_frame(data);
  ASSERT_TRUE(can.has_value());
  EXPECT_EQ(*can, frame_at(42, 0x123, {0xDE, 0xAD}));
  EXPECT_TRUE(to_can_frame(with_raw_dlc(logged(LoggedFrameType::data, false, 0x1, counting_bytes(8), 0), 0xF)))
      << "a raw DLC does not change the payload";
  EXPECT_FALSE(to_can_frame(logged(LoggedFrameType::data, true, 0x123, {}, 0))) << "extended";
  EXPECT_FALSE(to_can_frame(remote(false, 0x123, 0, 0))) << "remote";
  EXPECT_FALSE(to_can_frame(logged(LoggedFrameType::error, false, 0x80, {}, 0))) << "error";
  EXPECT_FALSE(to_can_frame(fd(false, 0x123, 0, {1}, 0))) << "fd";
  EXPECT_EQ(to_logged_frame(*can, iface("vcan0")), data);
}

TEST(LoggedFrame, FdFlagsSayBitRateSwitchAndErrorState) {
  EXPECT_TRUE(fd(false, 1, 1, {}, 0).bit_rate_switch());
  EXPECT_FALSE(fd(false, 1, 1, {}, 0).error_state_indicator());
  EXPECT_TRUE(fd(false, 1, 6, {}, 0).error_state_indicator());
  EXPECT_FALSE(fd(false, 1, 6, {}, 0).bit_rate_switch());
  EXPECT_TRUE(remote(false, 1, 4, 0).payload().empty()) << "a remote request carries no data";
}

TEST(CandumpLog, ReadingAndWritingAllocateNothing) {
  ASSERT_TRUE(hal::os::heap_allocations_counted()) << "link excavator_allocation_counter";
  std::vector<std::string> lines;
  for (const CanonicalLine& c : canonical_lines()) lines.push_back(c.line + "\n");
  for (const RefusedLine& r : refused_lines()) lines.push_back(r.line);
  CandumpLineBuffer buffer{};
  std::size_t written = 0;
  const std::uint64_t before = hal::os::heap_allocations();
  for (const std::string& line : lines) {
    const auto parsed = parse_candump_log_line(line);
    if (parsed && format_candump_log_line(*parsed, buffer).has_value()) ++written;
  }
  const std::uint64_t after = hal::os::heap_allocations();
  EXPECT_EQ(after - before, 0U);
  EXPECT_EQ(written, canonical_lines().size()) << "every canonical line, none of the refused ones";
}

}  // namespace
}  // namespace hal::can
