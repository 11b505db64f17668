// The JSON reader (firmware/program/json_reader.hpp): RFC 8259 accepted, everything else
// refused with the file, the line and column (counted by hand here) and what was expected.
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <string>

#include "firmware/program/json_reader.hpp"
#include "firmware/program/json_writer.hpp"

namespace excavator::program {
namespace {

JsonValue parse(std::string_view text, const JsonLimits& limits = {}) { return parse_json(text, "test.json", limits); }

/// The message parse() throws for `text`; fails the test when it accepts the text.
std::string refusal(std::string_view text, const JsonLimits& limits = {}) {
  try {
    parse(text, limits);
  } catch (const JsonError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

template <typename Access>
std::string access_error(Access access) {
  try {
    access();
  } catch (const JsonError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no JsonError";
  return "";
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// --- what it accepts -------------------------------------------------------------------------

TEST(JsonReaderAccepts, EveryKindOfValueWithMembersInTheirOrder) {
  const JsonValue v = parse(" \t\r\n{\"zeta\": [1, -2.5e3, true, false, null, \"s\"], \"alpha\": {}, \"mid\": []}\n");
  const JsonValue::Members& members = v.as_object();
  ASSERT_EQ(members.size(), 3u);
  EXPECT_EQ(members[0].first, "zeta");
  EXPECT_EQ(members[1].first, "alpha");
  EXPECT_EQ(members[2].first, "mid");
  const auto& list = v.member("zeta").as_array();
  ASSERT_EQ(list.size(), 6u);
  EXPECT_EQ(list[0].as_double(), 1.0);
  EXPECT_EQ(list[1].as_double(), -2500.0);
  EXPECT_TRUE(list[2].as_bool());
  EXPECT_FALSE(list[3].as_bool());
  EXPECT_TRUE(list[4].is_null());
  EXPECT_EQ(list[5].as_string(), "s");
  EXPECT_TRUE(v.member("alpha").as_object().empty());
  EXPECT_TRUE(v.member("mid").as_array().empty());
  EXPECT_EQ(v.find("nothing"), nullptr);
}

TEST(JsonReaderAccepts, TopLevelScalars) {
  EXPECT_EQ(parse("42").as_uint64(), 42u);
  EXPECT_EQ(parse("\"x\"").as_string(), "x");
  EXPECT_TRUE(parse("null").is_null());
  EXPECT_TRUE(parse(" true ").as_bool());
}

TEST(JsonReaderAccepts, EveryEscapeAndSurrogatePairs) {
  EXPECT_EQ(parse(R"("\"\\\/\b\f\n\r\t")").as_string(), "\"\\/\b\f\n\r\t");
  EXPECT_EQ(parse(R"("\u0041\u00e9\u20AC")").as_string(), "A\xc3\xa9\xe2\x82\xac");
  EXPECT_EQ(parse(R"("\ud83d\ude00")").as_string(), "\xf0\x9f\x98\x80");  // U+1F600
  EXPECT_EQ(parse(R"("\u0000")").as_string(), std::string(1, '\0'));
  EXPECT_EQ(parse("\"Sch\xc3\xa4ufel\"").as_string(), "Sch\xc3\xa4ufel");
}

TEST(JsonReaderAccepts, NumbersToTheNearestDouble) {
  EXPECT_EQ(bits(parse("0.1").as_double()), bits(0.1));
  EXPECT_EQ(bits(parse("1e-300").as_double()), bits(1e-300));
  EXPECT_EQ(bits(parse("-0").as_double()), bits(-0.0));
  EXPECT_EQ(bits(parse("4.9e-324").as_double()), 1u);  // the smallest denormal
  EXPECT_EQ(bits(parse("1.7976931348623157e308").as_double()), bits(std::numeric_limits<double>::max()));
  EXPECT_EQ(parse("1E+2").as_double(), 100.0);
  EXPECT_EQ(parse("12.5e-1").as_double(), 1.25);
  EXPECT_EQ(parse("6570.24").number_text(), "6570.24");
}

TEST(JsonReaderAccepts, WhatTheWriterWritesBitForBit) {
  const double values[] = {0.1,
                           1e-300,
                           4.9406564584124654e-324,
                           2.2250738585072009e-308,
                           -0.0,
                           1.0 / 3.0,
                           std::numeric_limits<double>::max(),
                           8.394500272758925e-06};
  JsonWriter w;
  w.begin_object();
  w.key("doubles").begin_array();
  for (const double v : values) w.number(v);
  w.end_array();
  w.key("max").integer(std::numeric_limits<std::uint64_t>::max());
  w.key("min").integer(std::numeric_limits<std::int64_t>::min());
  w.key("text").string("tab\t\"quote\" \\ \x01 \xc3\xa4");
  w.end_object();
  const JsonValue v = parse(w.text());
  const auto& doubles = v.member("doubles").as_array();
  ASSERT_EQ(doubles.size(), std::size(values));
  for (std::size_t i = 0; i < doubles.size(); ++i) EXPECT_EQ(bits(doubles[i].as_double()), bits(values[i])) << i;
  EXPECT_EQ(v.member("max").as_uint64(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(v.member("min").as_int64(), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(v.member("text").as_string(), "tab\t\"quote\" \\ \x01 \xc3\xa4");
}

TEST(JsonReaderAccepts, NestingUpToTheDepthLimit) {
  const std::string deep = std::string(64, '[') + std::string(64, ']');
  EXPECT_NO_THROW(parse(deep));
  JsonLimits three;
  three.max_depth = 3;
  EXPECT_NO_THROW(parse("{\"a\": [{}]}", three));
}

// --- what it refuses, and where ---------------------------------------------------------------

TEST(JsonReaderRefuses, StructuralErrorsWithLineAndColumn) {
  EXPECT_EQ(refusal(""),
            "test.json:1:1: expected a value (object, array, string, number, true, false or null), got the end of the "
            "text");
  EXPECT_EQ(refusal("{"), "test.json:1:2: expected a member name in double quotes, got the end of the text");
  EXPECT_EQ(refusal("{\"a\" 1}"), "test.json:1:6: expected ':' after the member name \"a\", got '1'");
  EXPECT_EQ(refusal("{\"a\": 1,}"),
            "test.json:1:9: expected a member name in double quotes, got '}' (JSON has no trailing commas)");
  EXPECT_EQ(refusal("{a: 1}"), "test.json:1:2: expected a member name in double quotes, got 'a'");
  EXPECT_EQ(refusal("{\"a\": 1 \"b\": 2}"),
            "test.json:1:9: expected ',' or '}' after the value of member \"a\", got '\"'");
  EXPECT_EQ(refusal("[1,]"),
            "test.json:1:4: expected a value (object, array, string, number, true, false or null), got ']' (JSON has "
            "no trailing commas)");
  EXPECT_EQ(refusal("[1 2]"), "test.json:1:4: expected ',' or ']' after element [0], got '2'");
  EXPECT_EQ(refusal("[1"), "test.json:1:3: expected ',' or ']' after element [0], got the end of the text");
  EXPECT_EQ(refusal("1 2"), "test.json:1:3: expected the end of the text after the top-level value, got '2'");
  EXPECT_EQ(refusal("{} // comment"), "test.json:1:4: expected the end of the text after the top-level value, got '/'");
  EXPECT_EQ(refusal("{\n  \"a\": 1,\n  \"b\" 2\n}"),
            "test.json:3:7: expected ':' after the member name \"b\", got '2'");
  EXPECT_EQ(refusal("\xef\xbb\xbf{}"),
            "test.json:1:1: expected a value (object, array, string, number, true, false or null), got a UTF-8 "
            "byte-order mark");
}

TEST(JsonReaderRefuses, DuplicateMemberNames) {
  EXPECT_EQ(refusal("{\"a\": 1,\n \"a\": 2}"), "test.json:2:2: duplicate member \"a\" (first at line 1)");
}

TEST(JsonReaderRefuses, LiteralsThatAreNotJson) {
  EXPECT_EQ(refusal("tru"), "test.json:1:1: expected true, got \"tru\"");
  EXPECT_EQ(refusal("nul"), "test.json:1:1: expected null, got \"nul\"");
  EXPECT_EQ(refusal("False"),
            "test.json:1:1: expected a value (object, array, string, number, true, false or null), got 'F'");
  EXPECT_EQ(refusal("[NaN]"),
            "test.json:1:2: expected a value (object, array, string, number, true, false or null), got NaN or "
            "Infinity (not JSON numbers)");
  EXPECT_EQ(refusal("Infinity"),
            "test.json:1:1: expected a value (object, array, string, number, true, false or null), got NaN or "
            "Infinity (not JSON numbers)");
  EXPECT_EQ(refusal("'a'"),
            "test.json:1:1: expected a value (object, array, string, number, true, false or null), got '''");
}

TEST(JsonReaderRefuses, NumbersOutsideTheGrammar) {
  EXPECT_EQ(refusal("01"),
            "test.json:1:2: expected '.', 'e' or the end of the number after a leading 0, got '1' (JSON numbers have "
            "no leading zeros)");
  EXPECT_EQ(refusal("1."), "test.json:1:3: expected a digit after the decimal point, got the end of the text");
  EXPECT_EQ(refusal(".5"),
            "test.json:1:1: expected a value (object, array, string, number, true, false or null), got '.'");
  EXPECT_EQ(refusal("-"), "test.json:1:2: expected a digit after '-', got the end of the text");
  EXPECT_EQ(refusal("-x"), "test.json:1:2: expected a digit after '-', got 'x'");
  EXPECT_EQ(refusal("1e"), "test.json:1:3: expected a digit in the exponent, got the end of the text");
  EXPECT_EQ(refusal("1e+"), "test.json:1:4: expected a digit in the exponent, got the end of the text");
  EXPECT_EQ(refusal("+1"),
            "test.json:1:1: expected a value (object, array, string, number, true, false or null), got '+'");
  EXPECT_EQ(refusal("0x10"), "test.json:1:2: expected the end of the text after the top-level value, got 'x'");
}

TEST(JsonReaderRefuses, NumbersBeyondADoublesRange) {
  EXPECT_EQ(refusal("[1e400]"),
            "test.json:1:2: expected a number within a double's range, got 1e400 (above 1.8e308 in magnitude)");
  EXPECT_EQ(refusal("-123456e305"),
            "test.json:1:1: expected a number within a double's range, got -123456e305 (above 1.8e308 in magnitude)");
  EXPECT_EQ(refusal("1e-400"),
            "test.json:1:1: expected a number within a double's range, got 1e-400 (below 4.9e-324 in magnitude, not "
            "zero)");
  EXPECT_EQ(refusal("0.0001e-321"),
            "test.json:1:1: expected a number within a double's range, got 0.0001e-321 (below 4.9e-324 in magnitude, "
            "not zero)");
  EXPECT_NO_THROW(parse("0e-99999"));  // zero is in range, however written
}

TEST(JsonReaderRefuses, MalformedStrings) {
  EXPECT_EQ(refusal("\"abc"),
            "test.json:1:5: expected the closing '\"' of the string that starts at line 1, column 1, got the end of "
            "the text");
  EXPECT_EQ(refusal("\"a\nb\""),
            "test.json:1:3: expected a character or an escape in a string, got the control character byte 0x0A (write "
            "it as an escape, e.g. \\n or \\u0009)");
  EXPECT_EQ(refusal("\"a\tb\""),
            "test.json:1:3: expected a character or an escape in a string, got the control character byte 0x09 (write "
            "it as an escape, e.g. \\n or \\u0009)");
  EXPECT_EQ(refusal(R"("\x")"),
            "test.json:1:3: expected an escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX), got 'x'");
  EXPECT_EQ(refusal(R"("\u12")"), "test.json:1:6: expected 4 hex digits after \\u, got '\"'");
  EXPECT_EQ(refusal(R"("\udc00")"), "test.json:1:2: expected a character, got a lone low surrogate \\udc00");
  EXPECT_EQ(refusal(R"("\ud83d")"),
            "test.json:1:8: expected the low surrogate (\\uDC00..\\uDFFF) that completes \\ud83d, got '\"'");
  EXPECT_EQ(refusal(R"("\ud83d\u0041")"),
            "test.json:1:8: expected a low surrogate (\\uDC00..\\uDFFF) after \\ud83d, got \\u0041");
  EXPECT_EQ(refusal("\"\xff\""), "test.json:1:2: expected UTF-8 text in a string, got the invalid UTF-8 byte 0xFF");
  EXPECT_EQ(refusal("\"\xc3\""), "test.json:1:2: expected UTF-8 text in a string, got the invalid UTF-8 byte 0xC3");
  EXPECT_EQ(refusal("\"\xed\xa0\x80\""),
            "test.json:1:2: expected UTF-8 text in a string, got the invalid UTF-8 byte 0xED");
}

TEST(JsonReaderRefuses, NestingDeeperThanTheLimitBeforeDescending) {
  EXPECT_EQ(refusal(std::string(65, '[') + std::string(65, ']')),
            "test.json:1:65: nesting deeper than the limit of 64 arrays and objects");
  // Far deeper than any stack would take if the parser descended first and checked later.
  EXPECT_EQ(refusal(std::string(1'000'000, '[')),
            "test.json:1:65: nesting deeper than the limit of 64 arrays and objects");
  JsonLimits two;
  two.max_depth = 2;
  EXPECT_EQ(refusal("{\"a\": {\"b\": []}}", two),
            "test.json:1:13: nesting deeper than the limit of 2 arrays and objects");
}

TEST(JsonReaderRefuses, TextLargerThanTheSizeLimit) {
  JsonLimits ten;
  ten.max_bytes = 10;
  EXPECT_NO_THROW(parse("[1,2,3,45]", ten));
  EXPECT_EQ(refusal("[1,2,3,456]", ten), "test.json: 11 bytes, more than the limit of 10");
}

// --- typed access -----------------------------------------------------------------------------

TEST(JsonReaderIntegers, AreExactAndWholeAndInRange) {
  EXPECT_EQ(parse("18446744073709551615").as_uint64(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(parse("9007199254740993").as_uint64(), 9007199254740993u);  // 2^53 + 1, no double has it
  EXPECT_EQ(parse("-9223372036854775808").as_int64(), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(parse("9223372036854775807").as_int64(), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(parse("2.0").as_uint64(), 2u);
  EXPECT_EQ(parse("1e3").as_uint64(), 1000u);
  EXPECT_EQ(parse("-0").as_uint64(), 0u);
  EXPECT_EQ(parse("-9.2233720368547758e18").as_int64(), std::numeric_limits<std::int64_t>::min());

  const std::string unsigned_range = "expected a whole number in 0..18446744073709551615";
  for (const char* bad :
       {"18446744073709551616", "-1", "1.5", "1e300", "1.8446744073709552e19", "\"7\"", "true", "null"}) {
    const JsonValue v = parse(std::string("{\"n\": ") + bad + "}");
    const std::string message = access_error([&] { v.member("n").as_uint64(); });
    EXPECT_NE(message.find("test.json: member n: " + unsigned_range), std::string::npos) << bad << ": " << message;
  }
  const JsonValue big = parse("{\"n\": 18446744073709551616}");
  EXPECT_EQ(access_error([&] { big.member("n").as_uint64(); }),
            "test.json: member n: " + unsigned_range + ", got the number 18446744073709551616 (line 1, column 7)");
  for (const char* bad : {"9223372036854775808", "-9223372036854775809", "9.3e18", "0.5", "1e300"}) {
    const JsonValue v = parse(std::string("[") + bad + "]");
    EXPECT_NE(access_error([&] {
                v.as_array()[0].as_int64();
              }).find("test.json: member [0]: expected a whole number in -9223372036854775808..9223372036854775807"),
              std::string::npos)
        << bad;
  }
}

TEST(JsonReaderAccess, WrongKindsNameTheMemberPathAndPosition) {
  const JsonValue v = parse("{\n  \"loop\": {\"ticks\": \"many\"},\n  \"list\": [1, {\"b\": [true]}]\n}");
  EXPECT_EQ(access_error([&] { v.member("loop").member("ticks").as_double(); }),
            "test.json: member loop.ticks: expected a number, got the string \"many\" (line 2, column 21)");
  EXPECT_EQ(access_error([&] { v.member("list").as_array()[1].member("b").as_array()[0].as_string(); }),
            "test.json: member list[1].b[0]: expected a string, got true (line 3, column 22)");
  EXPECT_EQ(access_error([&] { v.member("list").as_object(); }),
            "test.json: member list: expected an object, got an array (line 3, column 11)");
  EXPECT_EQ(access_error([&] { v.member("loop").member("compute_us"); }),
            "test.json: member loop.compute_us: expected in the object that starts at line 2, column 11, "
            "but it is missing");
  EXPECT_EQ(access_error([] { parse("[]").member("a"); }),
            "test.json: the top-level value: expected an object, got an array (line 1, column 1)");
  EXPECT_EQ(access_error([] { parse("1").as_bool(); }),
            "test.json: the top-level value: expected true or false, got the number 1 (line 1, column 1)");
}

// --- writing a parsed value back ----------------------------------------------------------------

TEST(JsonReaderWriteBack, ReproducesWhatTheWriterWrote) {
  JsonWriter w;
  w.begin_object();
  w.key("ticks").integer(std::numeric_limits<std::uint64_t>::max());
  w.key("offset").integer(std::int64_t{-5});
  w.key("lat").begin_object().key("p50").number(3500.0).key("max").number(6570.24).end_object();
  w.key("big").number(1e21);
  w.key("zero").number(-0.0);
  w.key("none").null();
  w.key("list").begin_array().string("a\"b").boolean(false).end_array();
  w.end_object();

  JsonWriter back;
  write_json_value(back, parse(w.text()));
  EXPECT_EQ(back.text(), w.text());
}

TEST(JsonReaderFile, ReadsAFileAndNamesOneItCannotRead) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "excavator-test-json-reader";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "ok.json") << "{\"a\": 1}\n";
    std::ofstream(dir / "bad.json") << "{\n\"a\": }\n";
  }
  EXPECT_EQ(read_json_file(dir / "ok.json").member("a").as_uint64(), 1u);
  try {
    read_json_file(dir / "bad.json");
    ADD_FAILURE() << "accepted bad.json";
  } catch (const JsonError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "bad.json").string() +
                                         ":2:6: expected a value (object, array, string, number, true, false or "
                                         "null), got '}'");
  }
  JsonLimits tiny;
  tiny.max_bytes = 4;
  EXPECT_THROW(read_json_file(dir / "ok.json", tiny), JsonError);
  try {
    read_json_file(dir / "missing.json");
    ADD_FAILURE() << "read a missing file";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("cannot read " + (dir / "missing.json").string()), std::string::npos) << message;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace excavator::program
