// JsonWriter (firmware/program/json_writer.hpp): the text of controller.json, plant.json and
// summary.json. Expected texts are written out by hand from RFC 8259; numbers are read back
// with strtod (the C library, not the code under test) and compared bit for bit.
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "firmware/program/json_writer.hpp"

namespace excavator::program {
namespace {

std::string one_string(std::string_view text) {
  JsonWriter w;
  w.string(text);
  return w.text();
}

std::string one_number(double value) {
  JsonWriter w;
  w.number(value);
  return w.text();
}

TEST(JsonWriterStrings, EscapesQuoteBackslashAndEveryControlCharacter) {
  EXPECT_EQ(one_string("say \"hi\" \\ bye"), "\"say \\\"hi\\\" \\\\ bye\"\n");
  EXPECT_EQ(one_string("\b\f\n\r\t"), "\"\\b\\f\\n\\r\\t\"\n");
  EXPECT_EQ(one_string(std::string_view("a\0b", 3)), "\"a\\u0000b\"\n");
  EXPECT_EQ(one_string("\x01\x1f"), "\"\\u0001\\u001f\"\n");
  for (int c = 0; c < 0x20; ++c) {
    const std::string text = one_string(std::string(1, static_cast<char>(c)));
    EXPECT_EQ(text.find_first_of(std::string("\x00\x01\x02\x03\x04\x05\x06\x07\x08\x09\x0a\x0b\x0c\x0d\x0e\x0f"
                                             "\x10\x11\x12\x13\x14\x15\x16\x17\x18\x19\x1a\x1b\x1c\x1d\x1e\x1f",
                                             32)),
              text.size() - 1)
        << "control character " << c << " appears raw in " << text;
  }
}

TEST(JsonWriterStrings, LeavesSlashDeleteAndUtf8AsTheyAre) {
  EXPECT_EQ(one_string("a/b"), "\"a/b\"\n");
  EXPECT_EQ(one_string("\x7f"), "\"\x7f\"\n");
  const std::string utf8 = "Sch\xc3\xa4ufel \xe2\x80\x94 \xf0\x9f\x98\x80";  // ä, an em dash, U+1F600
  EXPECT_EQ(one_string(utf8), "\"" + utf8 + "\"\n");
}

TEST(JsonWriterStrings, RefusesTextThatIsNotUtf8) {
  for (const std::string bad :
       {"\xc3", "\xff", "\x80", "\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "ok\xe2\x82"}) {
    JsonWriter w;
    EXPECT_THROW(w.string(bad), std::invalid_argument) << "bytes of length " << bad.size();
    JsonWriter k;
    k.begin_object();
    EXPECT_THROW(k.key(bad), std::invalid_argument);
  }
}

TEST(JsonWriterNumbers, AreTheShortestTextThatReadsBackBitForBit) {
  EXPECT_EQ(one_number(0.1), "0.1\n");
  EXPECT_EQ(one_number(1e-300), "1e-300\n");
  EXPECT_EQ(one_number(-0.0), "-0\n");
  EXPECT_EQ(one_number(0.0), "0\n");
  EXPECT_EQ(one_number(100.0), "100\n");
  EXPECT_EQ(one_number(309360.0), "309360\n");
  EXPECT_EQ(one_number(4.9406564584124654e-324), "5e-324\n");  // the smallest denormal
  EXPECT_EQ(one_number(DBL_MAX), "1.7976931348623157e+308\n");
  EXPECT_EQ(one_number(1e21), "1e+21\n");

  const double samples[] = {0.1,
                            1.0 / 3.0,
                            1e-300,
                            4.9406564584124654e-324,
                            2.2250738585072009e-308,
                            DBL_MIN,
                            DBL_MAX,
                            -0.0,
                            6570.24,
                            8.394500272758925e-06,
                            0.00010825,
                            7.5729e-05,
                            9007199254740993.0,
                            -1.2345678901234567e-89,
                            3.141592653589793};
  for (const double v : samples) {
    std::string text = one_number(v);
    ASSERT_EQ(text.back(), '\n');
    text.pop_back();
    char* end = nullptr;
    const double back = std::strtod(text.c_str(), &end);
    EXPECT_EQ(*end, '\0') << text;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(v)) << text;
    // Shortest: rounded to one significant digit fewer, the value no longer reads back.
    const std::string mantissa = text.substr(0, text.find('e'));
    std::string digits;
    for (const char c : mantissa) {
      if (c >= '0' && c <= '9') digits.push_back(c);
    }
    digits.erase(0, digits.find_first_not_of('0'));
    digits.erase(digits.find_last_not_of('0') + 1);
    const int significant = static_cast<int>(digits.size());
    EXPECT_LE(significant, 17) << text;
    if (significant > 1) {
      char shorter[320];
      std::snprintf(shorter, sizeof shorter, "%.*g", significant - 1, v);
      EXPECT_NE(std::strtod(shorter, nullptr), v) << text << " is not the shortest: " << shorter << " reads back too";
    }
  }
}

TEST(JsonWriterNumbers, NonFiniteBecomesNull) {
  EXPECT_EQ(one_number(std::numeric_limits<double>::quiet_NaN()), "null\n");
  EXPECT_EQ(one_number(std::numeric_limits<double>::infinity()), "null\n");
  EXPECT_EQ(one_number(-std::numeric_limits<double>::infinity()), "null\n");
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
}

TEST(JsonWriterNumbers, RoundedToSignificantDigitsAsPrintfG) {
  for (const double v : {200.702123, 1234567.0, 0.0001, 0.00001234567, -3.5, 0.0, 200.0}) {
    char expected[40];
    std::snprintf(expected, sizeof expected, "%.6g\n", v);
    JsonWriter w;
    w.number(v, 6);
    EXPECT_EQ(w.text(), expected);
    // The precision an ostream uses by default: plant.json's value has always been written so.
    std::ostringstream stream;
    stream << v << '\n';
    EXPECT_EQ(w.text(), stream.str());
  }
  JsonWriter w;
  EXPECT_THROW(w.number(1.0, 0), std::invalid_argument);
  EXPECT_THROW(w.number(1.0, 18), std::invalid_argument);
  JsonWriter n;
  n.number(std::numeric_limits<double>::infinity(), 6);
  EXPECT_EQ(n.text(), "null\n");
}

TEST(JsonWriterNumbers, IntegersAreExactAtEveryWidth) {
  const auto text_of = [](auto value) {
    JsonWriter w;
    w.integer(value);
    return w.text();
  };
  EXPECT_EQ(text_of(std::numeric_limits<std::uint64_t>::max()), "18446744073709551615\n");
  EXPECT_EQ(text_of(std::numeric_limits<std::int64_t>::min()), "-9223372036854775808\n");
  EXPECT_EQ(text_of(std::numeric_limits<std::int64_t>::max()), "9223372036854775807\n");
  EXPECT_EQ(text_of(std::uint64_t{9007199254740993}), "9007199254740993\n");  // 2^53 + 1: no double has it
  EXPECT_EQ(text_of(std::uint32_t{4294967295}), "4294967295\n");
  EXPECT_EQ(text_of(-1), "-1\n");
  EXPECT_EQ(text_of(0), "0\n");
}

TEST(JsonWriterLayout, TopLevelMembersOnTheirOwnLinesNestedOnesInline) {
  JsonWriter w;
  w.begin_object();
  w.key("scenario").string("homogeneous");
  w.key("samples").integer(200);
  w.key("reduced_model").boolean(false);
  w.key("norms").begin_array().number(0.1).number(2.5).end_array();
  w.key("paper").null();
  w.key("empty").begin_object().end_object();
  w.key("loop").begin_object();
  w.key("ticks").integer(7);
  w.key("latency").begin_object().key("p50").number(3500.0).key("max").number(6570.24).end_object();
  w.end_object();
  w.key("list").begin_array().end_array();
  w.end_object();
  EXPECT_EQ(w.text(),
            "{\n"
            "  \"scenario\": \"homogeneous\",\n"
            "  \"samples\": 200,\n"
            "  \"reduced_model\": false,\n"
            "  \"norms\": [0.1, 2.5],\n"
            "  \"paper\": null,\n"
            "  \"empty\": {},\n"
            "  \"loop\": {\"ticks\": 7, \"latency\": {\"p50\": 3500, \"max\": 6570.24}},\n"
            "  \"list\": []\n"
            "}\n");
}

TEST(JsonWriterLayout, ExpandedLevelsChooseHowDeepMembersGetTheirOwnLines) {
  const auto document = [](int levels) {
    JsonWriter w(levels);
    w.begin_object().key("a").begin_array().integer(1).begin_object().key("b").boolean(true).end_object().end_array();
    w.end_object();
    return w.text();
  };
  EXPECT_EQ(document(0), "{\"a\": [1, {\"b\": true}]}\n");
  EXPECT_EQ(document(1), "{\n  \"a\": [1, {\"b\": true}]\n}\n");
  EXPECT_EQ(document(2), "{\n  \"a\": [\n    1,\n    {\"b\": true}\n  ]\n}\n");
  EXPECT_EQ(document(3), "{\n  \"a\": [\n    1,\n    {\n      \"b\": true\n    }\n  ]\n}\n");
}

TEST(JsonWriterLayout, ScalarAndEmptyDocuments) {
  JsonWriter scalar;
  scalar.boolean(true);
  EXPECT_EQ(scalar.text(), "true\n");
  JsonWriter empty;
  empty.begin_object().end_object();
  EXPECT_EQ(empty.text(), "{}\n");
}

TEST(JsonWriterMisuse, IsALogicErrorNeverBrokenText) {
  {
    JsonWriter w;
    w.begin_object();
    EXPECT_THROW(w.integer(1), std::logic_error) << "a value without a key";
    EXPECT_THROW(w.end_array(), std::logic_error) << "closing the wrong container";
    w.key("a");
    EXPECT_THROW(w.key("b"), std::logic_error) << "two keys in a row";
    EXPECT_THROW(w.end_object(), std::logic_error) << "a key without its value";
    EXPECT_THROW((void)w.text(), std::logic_error) << "an incomplete document";
  }
  {
    JsonWriter w;
    w.begin_array();
    EXPECT_THROW(w.key("a"), std::logic_error) << "a key in an array";
    w.end_array();
    EXPECT_THROW(w.null(), std::logic_error) << "a second top-level value";
    EXPECT_THROW(w.end_array(), std::logic_error) << "closing what is not open";
  }
  JsonWriter nothing;
  EXPECT_THROW((void)nothing.text(), std::logic_error);
}

TEST(JsonWriterFile, WritesTheDocumentAndNamesAFileItCannotWrite) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "excavator-test-json-writer";
  std::filesystem::create_directories(dir);
  JsonWriter w;
  w.begin_object().key("a").integer(1).end_object();
  write_json_file(dir / "out.json", w);
  std::ifstream in(dir / "out.json", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "{\n  \"a\": 1\n}\n");
  std::filesystem::remove_all(dir);

  try {
    write_json_file(dir / "no-such-folder" / "out.json", w);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-folder/out.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace excavator::program
