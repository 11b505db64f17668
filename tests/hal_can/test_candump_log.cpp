// The candump log format: lines written exactly as can-utils writes them, read back to the
// same frame, real can-utils lines understood, and every kind of malformed line refused with
// the column and the reason. Expected lines are written out by hand from the format
// (can-utils candump.c "(%010lu.%06lu) %s %s", lib.c: "%03X#" and "%02X" per byte).
#include "hal/can/candump_log.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace hal::can {

void PrintTo(CandumpFormatError error, std::ostream* out) { *out << to_string(error); }
void PrintTo(CandumpParseError::Kind kind, std::ostream* out) { *out << to_string(kind); }

namespace {

CanFrame frame_at(std::int64_t timestamp_ns, std::uint16_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame frame = make_frame(id, std::span<const std::uint8_t>(bytes.begin(), bytes.size()));
  frame.timestamp_ns = timestamp_ns;
  return frame;
}

CandumpLogWriter writer_for(std::string_view name) { return CandumpLogWriter::for_interface(name).value(); }

std::string format_line(const CandumpLogWriter& writer, const CanFrame& frame) {
  CandumpLogWriter::LineBuffer buffer{};
  const auto line = writer.format(frame, buffer);
  EXPECT_TRUE(line.has_value());
  return line ? std::string(*line) : std::string();
}

TEST(CandumpLogWriter, WritesTheIssuesExampleLine) {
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
  EXPECT_EQ(format_line(writer, frame_at(9'223'372'036'854'775'807, 0x100, {})),
            "(9223372036.854775) can0 100#\n")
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
  EXPECT_EQ(writer.format(invalid, buffer).error(), CandumpFormatError::invalid_frame);
  EXPECT_EQ(writer.format(frame_at(-1, 0x100, {}), buffer).error(), CandumpFormatError::negative_timestamp);
  EXPECT_FALSE(CandumpLogWriter::for_interface("").has_value());
  EXPECT_FALSE(CandumpLogWriter::for_interface("sixteen_chars_16").has_value());
  EXPECT_FALSE(CandumpLogWriter::for_interface("vcan 0").has_value());
  EXPECT_FALSE(CandumpLogWriter::for_interface("vcan\n").has_value());
}

TEST(CandumpLog, EveryLengthAndIdentifierRangeSurvivesTheRoundTrip) {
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
      const auto entry = parse_candump_log_line(line);
      ASSERT_TRUE(entry.has_value()) << line << describe(entry.error());
      EXPECT_TRUE(carry_same_message(entry->frame, sent)) << line;
      EXPECT_EQ(entry->frame.timestamp_ns, sent.timestamp_ns - sent.timestamp_ns % 1000) << line;
      EXPECT_EQ(entry->interface_name, "vcan0");
      EXPECT_FALSE(entry->remote_request);
      EXPECT_EQ(entry->direction, CandumpDirection::unknown);
      ++lines;
    }
  }
  EXPECT_EQ(lines, 63);
}

TEST(CandumpLog, ReadsTheLinesCanUtilsWrites) {
  // As in tests/sandbox/roundtrip.sh, which gets them from the real candump.
  const auto plain = parse_candump_log_line("(1700000000.000000) vcan0 123#DEADBEEF\n");
  ASSERT_TRUE(plain.has_value()) << describe(plain.error());
  EXPECT_EQ(plain->frame.id, 0x123);
  EXPECT_EQ(plain->frame.dlc, 4);
  EXPECT_EQ(plain->frame.data, (std::array<std::uint8_t, 8>{0xDE, 0xAD, 0xBE, 0xEF, 0, 0, 0, 0}));
  EXPECT_EQ(plain->frame.timestamp_ns, 1'700'000'000'000'000'000);

  // candump -x marks received / transmitted; several interfaces are right-aligned.
  const auto transmitted = parse_candump_log_line("(1700000001.250000)  can0 456#0011223344556677 T");
  ASSERT_TRUE(transmitted.has_value()) << describe(transmitted.error());
  EXPECT_EQ(transmitted->interface_name, "can0");
  EXPECT_EQ(transmitted->direction, CandumpDirection::transmitted);
  EXPECT_EQ(transmitted->frame.dlc, 8);
  EXPECT_EQ(transmitted->frame.data[7], 0x77);
  EXPECT_EQ(transmitted->frame.timestamp_ns, 1'700'000'001'250'000'000);
  const auto empty_received = parse_candump_log_line("(1.000001) vcan0 000# R\r\n");
  ASSERT_TRUE(empty_received.has_value()) << describe(empty_received.error());
  EXPECT_EQ(empty_received->direction, CandumpDirection::received);
  EXPECT_EQ(empty_received->frame.dlc, 0);
  EXPECT_EQ(empty_received->frame.timestamp_ns, 1'000'001'000);

  // What can-utils also accepts: lower case, '.' between bytes, the raw DLC of an 8-byte frame.
  const auto lenient = parse_candump_log_line("(0000000005.000000) vcan0 7ff#de.ad.be.ef");
  ASSERT_TRUE(lenient.has_value()) << describe(lenient.error());
  EXPECT_EQ(lenient->frame.id, 0x7FF);
  EXPECT_EQ(lenient->frame.data[3], 0xEF);
  const auto raw_dlc = parse_candump_log_line("(5.000000) vcan0 123#1122334455667788_C");
  ASSERT_TRUE(raw_dlc.has_value()) << describe(raw_dlc.error());
  EXPECT_EQ(raw_dlc->frame.dlc, 8);
}

TEST(CandumpLog, ReadsRemoteRequestsWithAndWithoutLength) {
  const auto bare = parse_candump_log_line("(1.000000) vcan0 123#R");
  ASSERT_TRUE(bare.has_value()) << describe(bare.error());
  EXPECT_TRUE(bare->remote_request);
  EXPECT_EQ(bare->frame.dlc, 0);
  const auto with_length = parse_candump_log_line("(1.000000) vcan0 123#R4");
  ASSERT_TRUE(with_length.has_value()) << describe(with_length.error());
  EXPECT_TRUE(with_length->remote_request);
  EXPECT_EQ(with_length->frame.dlc, 4);
  EXPECT_EQ(with_length->frame.data, (std::array<std::uint8_t, 8>{}));
  const auto raw = parse_candump_log_line("(1.000000) vcan0 123#R8_9 R");
  ASSERT_TRUE(raw.has_value()) << describe(raw.error());
  EXPECT_EQ(raw->frame.dlc, 8);
  EXPECT_EQ(raw->direction, CandumpDirection::received);
}

struct RefusedLine {
  std::string_view line;
  CandumpParseError::Kind kind;
  std::size_t column;
  std::string_view reason_contains;
};

class CandumpLogRefuses : public ::testing::TestWithParam<RefusedLine> {};

TEST_P(CandumpLogRefuses, NamingTheColumnAndTheReason) {
  const RefusedLine& expected = GetParam();
  const auto entry = parse_candump_log_line(expected.line);
  ASSERT_FALSE(entry.has_value()) << "accepted: " << expected.line;
  const CandumpParseError& error = entry.error();
  EXPECT_EQ(error.kind, expected.kind) << expected.line << " -> " << describe(error);
  EXPECT_EQ(error.column, expected.column) << expected.line << " -> " << describe(error);
  EXPECT_NE(error.reason.find(expected.reason_contains), std::string_view::npos)
      << expected.line << " -> " << describe(error);
}

using Kind = CandumpParseError::Kind;
// Columns are 1-based and counted by hand; "(1700000000.000000) vcan0 " is 26 characters,
// so the frame starts in column 27.
INSTANTIATE_TEST_SUITE_P(
    MalformedAndUnsupported, CandumpLogRefuses,
    ::testing::Values(
        RefusedLine{"", Kind::malformed, 1, "empty"},
        RefusedLine{"1700000000.000000 vcan0 123#00", Kind::malformed, 1, "'('"},
        RefusedLine{"().000000) vcan0 123#00", Kind::malformed, 2, "seconds"},
        RefusedLine{"(1700000000,000000) vcan0 123#00", Kind::malformed, 12, "'.'"},
        RefusedLine{"(1700000000.00000) vcan0 123#00", Kind::malformed, 18, "6 digits"},
        RefusedLine{"(1700000000.0000000) vcan0 123#00", Kind::malformed, 19, "exactly 6"},
        RefusedLine{"(1700000000.000000 vcan0 123#00", Kind::malformed, 19, "')'"},
        RefusedLine{"(99999999999.000000) vcan0 123#00", Kind::malformed, 2, "out of range"},
        RefusedLine{"(1700000000.000000)vcan0 123#00", Kind::malformed, 20, "space after the timestamp"},
        RefusedLine{"(1700000000.000000) ", Kind::malformed, 20, "interface name"},
        RefusedLine{"(1700000000.000000) sixteen_chars_16 123#00", Kind::malformed, 21, "longer than 15"},
        RefusedLine{"(1700000000.000000) vcan0", Kind::malformed, 26, "the frame (ID#DATA)"},
        RefusedLine{"(1700000000.000000) vcan0 123", Kind::malformed, 30, "'#'"},
        RefusedLine{"(1700000000.000000) vcan0 12#00", Kind::malformed, 27, "3 hex digits"},
        RefusedLine{"(1700000000.000000) vcan0 1G3#00", Kind::malformed, 28, "not hexadecimal"},
        RefusedLine{"(1700000000.000000) vcan0 800#00", Kind::malformed, 27, "above 7FF"},
        RefusedLine{"(1700000000.000000) vcan0 123#ABC", Kind::malformed, 33, "odd number"},
        RefusedLine{"(1700000000.000000) vcan0 123#0X", Kind::malformed, 32, "pairs of hex"},
        RefusedLine{"(1700000000.000000) vcan0 123#001122334455667788", Kind::malformed, 47, "more than 8"},
        RefusedLine{"(1700000000.000000) vcan0 123#0011_9", Kind::malformed, 35, "after 8 data bytes"},
        RefusedLine{"(1700000000.000000) vcan0 123#1122334455667788_8", Kind::malformed, 48, "raw DLC 9 to F"},
        RefusedLine{"(1700000000.000000) vcan0 123#R9", Kind::malformed, 32, "0 to 8"},
        RefusedLine{"(1700000000.000000) vcan0 123#00 X", Kind::malformed, 34, "after the frame"},
        RefusedLine{"(1700000000.000000) vcan0 123#00 R extra", Kind::malformed, 34, "after the frame"},
        RefusedLine{"(1700000000.000000) vcan0 1ABCDE12#C0FFEE", Kind::unsupported_frame, 27, "29-bit"},
        RefusedLine{"(1700000000.000000) vcan0 20000040#0000000000000000", Kind::unsupported_frame, 27,
                    "error frame"},
        RefusedLine{"(1700000000.000000) vcan0 C0000000#00", Kind::malformed, 27, "above 1FFFFFFF"},
        RefusedLine{"(1700000000.000000) vcan0 123##1AABB", Kind::unsupported_frame, 31, "CAN FD"}));

TEST(CandumpLog, DescribeSaysWhereAndWhy) {
  const auto entry = parse_candump_log_line("(1700000000.00000) vcan0 123#00");
  ASSERT_FALSE(entry.has_value());
  EXPECT_EQ(describe(entry.error()), "column 18: expected 6 digits of microseconds");
  const auto extended = parse_candump_log_line("(1700000000.000000) vcan0 1ABCDE12#C0FFEE");
  ASSERT_FALSE(extended.has_value());
  EXPECT_EQ(describe(extended.error()),
            "column 27: unsupported frame: 29-bit extended identifier: this bus uses 11-bit identifiers");
}

}  // namespace
}  // namespace hal::can
