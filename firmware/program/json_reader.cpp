#include "firmware/program/json_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>
#include <unordered_map>

namespace excavator::program {

namespace {

constexpr const char* kAnyValue = "a value (object, array, string, number, true, false or null)";

bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// A byte for a message: 'x' when printable ASCII, else its hex value.
std::string shown_byte(char c) {
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x20 && byte < 0x7F) return std::string("'") + c + "'";
  static constexpr char kHex[] = "0123456789ABCDEF";
  return std::string("byte 0x") + kHex[byte >> 4] + kHex[byte & 0x0F];
}

/// A string's value for a message: at most 40 bytes, non-printable bytes as \xNN.
std::string shown_string(const std::string& text) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size() && i < 40; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte >= 0x20 && byte < 0x7F && byte != '"' && byte != '\\') {
      out.push_back(text[i]);
    } else {
      out += std::string("\\x") + kHex[byte >> 4] + kHex[byte & 0x0F];
    }
  }
  if (text.size() > 40) out += "…";
  return out + "\"";
}

/// A number's text without fraction or exponent ("12", "-3"): convertible digit by digit.
bool is_integer_text(const std::string& text) { return text.find_first_of(".eE") == std::string::npos; }

void append_utf8(std::string& out, std::uint32_t code_point) {
  const auto byte = [&out](std::uint32_t b) { out.push_back(static_cast<char>(static_cast<unsigned char>(b))); };
  if (code_point < 0x80) {
    byte(code_point);
  } else if (code_point < 0x800) {
    byte(0xC0 | (code_point >> 6));
    byte(0x80 | (code_point & 0x3F));
  } else if (code_point < 0x10000) {
    byte(0xE0 | (code_point >> 12));
    byte(0x80 | ((code_point >> 6) & 0x3F));
    byte(0x80 | (code_point & 0x3F));
  } else {
    byte(0xF0 | (code_point >> 18));
    byte(0x80 | ((code_point >> 12) & 0x3F));
    byte(0x80 | ((code_point >> 6) & 0x3F));
    byte(0x80 | (code_point & 0x3F));
  }
}

/// For a decimal number out of a double's range: true when it is too large (rather than too
/// small). The decimal exponent of its first significant digit decides: those two cases lie
/// more than 600 decades apart.
bool beyond_largest_double(std::string_view number) {
  long long exponent = 0;
  const std::size_t e = number.find_first_of("eE");
  if (e != std::string_view::npos) {
    // Saturated: an exponent of a thousand digits is as far out as one of four.
    for (std::size_t i = e + 1; i < number.size(); ++i) {
      if (is_digit(number[i]) && exponent < 1'000'000) exponent = exponent * 10 + (number[i] - '0');
    }
    if (number.find('-', e) != std::string_view::npos) exponent = -exponent;
  }
  const std::string_view mantissa = number.substr(0, e);
  const std::size_t point = mantissa.find('.');
  const std::size_t integer_end = point == std::string_view::npos ? mantissa.size() : point;
  const std::size_t first = mantissa.find_first_of("123456789");
  if (first == std::string_view::npos) return false;
  const long long position = first < integer_end ? static_cast<long long>(integer_end - first) - 1
                                                 : -static_cast<long long>(first - integer_end);
  return exponent + position >= 0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The parser: recursive descent over the RFC 8259 grammar, one function per production.

class JsonParser {
 public:
  JsonParser(std::string_view text, std::shared_ptr<const std::string> source, const JsonLimits& limits)
      : text_(text), source_(std::move(source)), limits_(limits) {}

  JsonValue document() {
    if (text_.size() > limits_.max_bytes) {
      throw JsonError(*source_ + ": " + std::to_string(text_.size()) + " bytes, more than the limit of " +
                      std::to_string(limits_.max_bytes));
    }
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") {
      fail("expected " + std::string(kAnyValue) + ", got a UTF-8 byte-order mark");
    }
    JsonValue root = value(0, "");
    skip_whitespace();
    if (!at_end()) fail("expected the end of the text after the top-level value, got " + got());
    return root;
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return text_[pos_]; }
  std::size_t column() const { return pos_ - line_start_ + 1; }

  std::string got() const { return at_end() ? "the end of the text" : shown_byte(peek()); }

  [[noreturn]] void fail_at(std::size_t line, std::size_t column, const std::string& message) const {
    throw JsonError(*source_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message);
  }
  [[noreturn]] void fail(const std::string& message) const { fail_at(line_, column(), message); }

  void skip_whitespace() {
    while (!at_end()) {
      const char c = peek();
      if (c == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      } else if (c != ' ' && c != '\t' && c != '\r') {
        return;
      }
      ++pos_;
    }
  }

  /// One value; `depth` = how many containers enclose it.
  JsonValue value(std::size_t depth, std::string path) {
    skip_whitespace();
    JsonValue v;
    v.source_ = source_;
    v.path_ = std::move(path);
    v.line_ = line_;
    v.column_ = column();
    if (at_end()) fail("expected " + std::string(kAnyValue) + ", got the end of the text");
    switch (peek()) {
      case '{': object(v, depth); break;
      case '[': array(v, depth); break;
      case '"':
        v.kind_ = JsonValue::Kind::string;
        string(v.text_);
        break;
      case 't':
        literal("true");
        v.kind_ = JsonValue::Kind::boolean;
        v.boolean_ = true;
        break;
      case 'f':
        literal("false");
        v.kind_ = JsonValue::Kind::boolean;
        v.boolean_ = false;
        break;
      case 'n':
        literal("null");
        v.kind_ = JsonValue::Kind::null;
        break;
      default:
        if (peek() == '-' || is_digit(peek())) {
          number(v);
        } else if (text_.substr(pos_, 3) == "NaN" || text_.substr(pos_, 8) == "Infinity") {
          fail("expected " + std::string(kAnyValue) + ", got NaN or Infinity (not JSON numbers)");
        } else {
          fail("expected " + std::string(kAnyValue) + ", got " + got());
        }
    }
    return v;
  }

  /// Checked before descending, so the depth of the C++ stack is bounded by the limit.
  void enter_container(std::size_t depth) const {
    if (depth + 1 > limits_.max_depth) {
      fail("nesting deeper than the limit of " + std::to_string(limits_.max_depth) + " arrays and objects");
    }
  }

  void object(JsonValue& v, std::size_t depth) {
    enter_container(depth);
    v.kind_ = JsonValue::Kind::object;
    ++pos_;  // '{'
    skip_whitespace();
    if (!at_end() && peek() == '}') {
      ++pos_;
      return;
    }
    std::unordered_map<std::string, std::size_t> index;  // name -> member, for duplicates
    for (;;) {
      skip_whitespace();
      if (at_end() || peek() != '"') {
        const bool trailing = !v.members_.empty() && !at_end() && peek() == '}';
        fail("expected a member name in double quotes, got " + got() +
             (trailing ? " (JSON has no trailing commas)" : ""));
      }
      const std::size_t name_line = line_, name_column = column();
      std::string name;
      string(name);
      if (const auto seen = index.find(name); seen != index.end()) {
        const JsonValue& first = v.members_[seen->second].second;
        fail_at(name_line, name_column,
                "duplicate member " + shown_string(name) + " (first at line " + std::to_string(first.line_) + ")");
      }
      skip_whitespace();
      if (at_end() || peek() != ':') {
        fail("expected ':' after the member name " + shown_string(name) + ", got " + got());
      }
      ++pos_;
      std::string path = v.path_.empty() ? name : v.path_ + "." + name;
      JsonValue member = value(depth + 1, std::move(path));
      index.emplace(name, v.members_.size());
      v.members_.emplace_back(std::move(name), std::move(member));
      skip_whitespace();
      if (!at_end() && peek() == ',') {
        ++pos_;
        continue;
      }
      if (!at_end() && peek() == '}') {
        ++pos_;
        return;
      }
      fail("expected ',' or '}' after the value of member " + shown_string(v.members_.back().first) + ", got " + got());
    }
  }

  void array(JsonValue& v, std::size_t depth) {
    enter_container(depth);
    v.kind_ = JsonValue::Kind::array;
    ++pos_;  // '['
    skip_whitespace();
    if (!at_end() && peek() == ']') {
      ++pos_;
      return;
    }
    for (;;) {
      skip_whitespace();
      if (!at_end() && peek() == ']') {
        fail("expected " + std::string(kAnyValue) + ", got ']' (JSON has no trailing commas)");
      }
      v.elements_.push_back(value(depth + 1, v.path_ + "[" + std::to_string(v.elements_.size()) + "]"));
      skip_whitespace();
      if (!at_end() && peek() == ',') {
        ++pos_;
        continue;
      }
      if (!at_end() && peek() == ']') {
        ++pos_;
        return;
      }
      fail("expected ',' or ']' after element [" + std::to_string(v.elements_.size() - 1) + "], got " + got());
    }
  }

  void literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) {
      fail("expected " + std::string(word) + ", got " + shown_string(std::string(text_.substr(pos_, word.size()))));
    }
    pos_ += word.size();
  }

  std::uint32_t hex4() {
    std::uint32_t code = 0;
    for (int i = 0; i < 4; ++i) {
      if (at_end()) fail("expected 4 hex digits after \\u, got the end of the text");
      const char c = peek();
      std::uint32_t digit = 0;
      if (is_digit(c)) {
        digit = static_cast<std::uint32_t>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        digit = static_cast<std::uint32_t>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        digit = static_cast<std::uint32_t>(c - 'A' + 10);
      } else {
        fail("expected 4 hex digits after \\u, got " + got());
      }
      code = code * 16 + digit;
      ++pos_;
    }
    return code;
  }

  void escape(std::string& out) {
    ++pos_;  // '\'
    if (at_end()) fail("expected an escape after '\\', got the end of the text");
    const char c = peek();
    ++pos_;
    switch (c) {
      case '"': out.push_back('"'); return;
      case '\\': out.push_back('\\'); return;
      case '/': out.push_back('/'); return;
      case 'b': out.push_back('\b'); return;
      case 'f': out.push_back('\f'); return;
      case 'n': out.push_back('\n'); return;
      case 'r': out.push_back('\r'); return;
      case 't': out.push_back('\t'); return;
      case 'u': break;
      default: --pos_; fail("expected an escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX), got " + got());
    }
    const std::size_t escape_column = column() - 2;
    std::uint32_t code = hex4();
    if (code >= 0xDC00 && code <= 0xDFFF) {
      fail_at(line_, escape_column,
              "expected a character, got a lone low surrogate \\u" + std::string(text_.substr(pos_ - 4, 4)));
    }
    if (code >= 0xD800 && code <= 0xDBFF) {
      // Outside the Basic Multilingual Plane: a UTF-16 pair, RFC 8259 §7.
      if (text_.substr(pos_, 2) != "\\u") {
        fail("expected the low surrogate (\\uDC00..\\uDFFF) that completes \\u" +
             std::string(text_.substr(pos_ - 4, 4)) + ", got " + got());
      }
      pos_ += 2;
      const std::uint32_t low = hex4();
      if (low < 0xDC00 || low > 0xDFFF) {
        fail_at(line_, column() - 6,
                "expected a low surrogate (\\uDC00..\\uDFFF) after \\u" + std::string(text_.substr(pos_ - 10, 4)) +
                    ", got \\u" + std::string(text_.substr(pos_ - 4, 4)));
      }
      code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
    }
    append_utf8(out, code);
  }

  void string(std::string& out) {
    const std::size_t start_line = line_, start_column = column();
    ++pos_;  // opening '"'
    for (;;) {
      if (at_end()) {
        fail("expected the closing '\"' of the string that starts at line " + std::to_string(start_line) + ", column " +
             std::to_string(start_column) + ", got the end of the text");
      }
      const char c = peek();
      const auto byte = static_cast<unsigned char>(c);
      if (c == '"') {
        ++pos_;
        return;
      }
      if (c == '\\') {
        escape(out);
      } else if (byte < 0x20) {
        fail("expected a character or an escape in a string, got the control character " + shown_byte(c) +
             " (write it as an escape, e.g. \\n or \\u0009)");
      } else {
        const std::size_t length = utf8_sequence_length(text_, pos_);
        if (length == 0) fail("expected UTF-8 text in a string, got the invalid UTF-8 " + shown_byte(c));
        out.append(text_.substr(pos_, length));
        pos_ += length;
      }
    }
  }

  void digits() {
    while (!at_end() && is_digit(peek())) ++pos_;
  }

  void number(JsonValue& v) {
    const std::size_t start = pos_;
    if (peek() == '-') ++pos_;
    if (at_end() || !is_digit(peek())) fail("expected a digit after '-', got " + got());
    if (peek() == '0') {
      ++pos_;
      if (!at_end() && is_digit(peek())) {
        fail("expected '.', 'e' or the end of the number after a leading 0, got " + got() +
             " (JSON numbers have no leading zeros)");
      }
    } else {
      digits();
    }
    if (!at_end() && peek() == '.') {
      ++pos_;
      if (at_end() || !is_digit(peek())) fail("expected a digit after the decimal point, got " + got());
      digits();
    }
    if (!at_end() && (peek() == 'e' || peek() == 'E')) {
      ++pos_;
      if (!at_end() && (peek() == '+' || peek() == '-')) ++pos_;
      if (at_end() || !is_digit(peek())) fail("expected a digit in the exponent, got " + got());
      digits();
    }
    const std::string_view literal = text_.substr(start, pos_ - start);
    double value = 0.0;
    const auto result = std::from_chars(literal.data(), literal.data() + literal.size(), value);
    if (result.ec == std::errc::result_out_of_range) {
      fail_at(v.line_, v.column_,
              "expected a number within a double's range, got " + std::string(literal) +
                  (beyond_largest_double(literal) ? " (above 1.8e308 in magnitude)"
                                                  : " (below 4.9e-324 in magnitude, not zero)"));
    }
    if (result.ec != std::errc() || result.ptr != literal.data() + literal.size()) {
      fail_at(v.line_, v.column_, "expected a number, got " + std::string(literal));
    }
    v.kind_ = JsonValue::Kind::number;
    v.number_ = value;
    v.text_ = std::string(literal);
  }

  std::string_view text_;
  std::shared_ptr<const std::string> source_;
  JsonLimits limits_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t line_start_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Typed access.

std::string JsonValue::describe() const {
  switch (kind_) {
    case Kind::null: return "null";
    case Kind::boolean: return boolean_ ? "true" : "false";
    case Kind::number: return "the number " + text_;
    case Kind::string: return "the string " + shown_string(text_);
    case Kind::array: return "an array";
    case Kind::object: return "an object";
  }
  return "a value";
}

void JsonValue::fail_expected(std::string_view expected) const {
  const std::string where = path_.empty() ? "the top-level value" : "member " + path_;
  throw JsonError(*source_ + ": " + where + ": expected " + std::string(expected) + ", got " + describe() + " (line " +
                  std::to_string(line_) + ", column " + std::to_string(column_) + ")");
}

bool JsonValue::as_bool() const {
  if (kind_ != Kind::boolean) fail_expected("true or false");
  return boolean_;
}

double JsonValue::as_double() const {
  if (kind_ != Kind::number) fail_expected("a number");
  return number_;
}

std::uint64_t JsonValue::as_uint64() const {
  constexpr const char* kExpected = "a whole number in 0..18446744073709551615";
  if (kind_ != Kind::number) fail_expected(kExpected);
  if (is_integer_text(text_) && text_.front() != '-') {
    std::uint64_t value = 0;
    const auto result = std::from_chars(text_.data(), text_.data() + text_.size(), value);
    if (result.ec != std::errc()) fail_expected(kExpected);
    return value;
  }
  // 2.0, 1e3, -0: whole values written another way. The bounds are powers of two, exact as
  // doubles, and the comparison comes before the cast, which is then exact.
  if (!(number_ == std::trunc(number_) && number_ >= 0.0 && number_ < 18446744073709551616.0)) fail_expected(kExpected);
  return static_cast<std::uint64_t>(number_);
}

std::int64_t JsonValue::as_int64() const {
  constexpr const char* kExpected = "a whole number in -9223372036854775808..9223372036854775807";
  if (kind_ != Kind::number) fail_expected(kExpected);
  if (is_integer_text(text_)) {
    std::int64_t value = 0;
    const auto result = std::from_chars(text_.data(), text_.data() + text_.size(), value);
    if (result.ec != std::errc()) fail_expected(kExpected);
    return value;
  }
  if (!(number_ == std::trunc(number_) && number_ >= -9223372036854775808.0 && number_ < 9223372036854775808.0)) {
    fail_expected(kExpected);
  }
  return static_cast<std::int64_t>(number_);
}

const std::string& JsonValue::as_string() const {
  if (kind_ != Kind::string) fail_expected("a string");
  return text_;
}

const std::vector<JsonValue>& JsonValue::as_array() const {
  if (kind_ != Kind::array) fail_expected("an array");
  return elements_;
}

const JsonValue::Members& JsonValue::as_object() const {
  if (kind_ != Kind::object) fail_expected("an object");
  return members_;
}

const JsonValue* JsonValue::find(std::string_view name) const {
  for (const auto& [key, value] : as_object()) {
    if (key == name) return &value;
  }
  return nullptr;
}

const JsonValue& JsonValue::member(std::string_view name) const {
  if (const JsonValue* found = find(name)) return *found;
  const std::string path = path_.empty() ? std::string(name) : path_ + "." + std::string(name);
  throw JsonError(*source_ + ": member " + path + ": expected in the object that starts at line " +
                  std::to_string(line_) + ", column " + std::to_string(column_) + ", but it is missing");
}

// ---------------------------------------------------------------------------------------------

JsonValue parse_json(std::string_view text, std::string_view source_name, const JsonLimits& limits) {
  return JsonParser(text, std::make_shared<const std::string>(source_name), limits).document();
}

JsonValue read_json_file(const std::filesystem::path& file, const JsonLimits& limits) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) throw std::runtime_error("cannot read " + file.string() + ": " + error.message());
  if (size > limits.max_bytes) {
    throw JsonError(file.string() + ": " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(limits.max_bytes));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("cannot read " + file.string());
  return parse_json(text, file.string(), limits);
}

void write_json_value(JsonWriter& out, const JsonValue& value) {
  switch (value.kind()) {
    case JsonValue::Kind::null: out.null(); return;
    case JsonValue::Kind::boolean: out.boolean(value.as_bool()); return;
    case JsonValue::Kind::string: out.string(value.as_string()); return;
    case JsonValue::Kind::number: {
      // Integer text stays exact (2^64 − 1 has no double); "-0" keeps its sign as a double.
      const std::string& text = value.number_text();
      if (is_integer_text(text) && text != "-0") {
        std::uint64_t magnitude = 0;
        const bool negative = text.front() == '-';
        const char* digits_begin = text.data() + (negative ? 1 : 0);
        if (std::from_chars(digits_begin, text.data() + text.size(), magnitude).ec == std::errc()) {
          if (!negative) {
            out.integer(magnitude);
            return;
          }
          std::int64_t signed_value = 0;
          if (std::from_chars(text.data(), text.data() + text.size(), signed_value).ec == std::errc()) {
            out.integer(signed_value);
            return;
          }
        }
      }
      out.number(value.as_double());
      return;
    }
    case JsonValue::Kind::array:
      out.begin_array();
      for (const JsonValue& element : value.as_array()) write_json_value(out, element);
      out.end_array();
      return;
    case JsonValue::Kind::object:
      out.begin_object();
      for (const auto& [name, member] : value.as_object()) {
        out.key(name);
        write_json_value(out, member);
      }
      out.end_object();
      return;
  }
}

}  // namespace excavator::program
