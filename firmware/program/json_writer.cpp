#include "firmware/program/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace excavator::program {

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::size_t utf8_sequence_length(std::string_view text, std::size_t at) {
  const auto byte = [&text](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(at);
  if (lead < 0x80) return 1;
  // RFC 3629 §4: the lead byte fixes the length and the range allowed for the second byte,
  // which is what excludes overlong forms, the surrogates D800..DFFF and anything past 10FFFF.
  std::size_t length = 0;
  unsigned char second_min = 0x80, second_max = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) second_min = 0xA0;
    if (lead == 0xED) second_max = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) second_min = 0x90;
    if (lead == 0xF4) second_max = 0x8F;
  } else {
    return 0;  // a continuation byte, C0/C1 (always overlong), or F5..FF
  }
  if (text.size() - at < length) return 0;
  if (byte(at + 1) < second_min || byte(at + 1) > second_max) return 0;
  for (std::size_t i = 2; i < length; ++i) {
    if (byte(at + i) < 0x80 || byte(at + i) > 0xBF) return 0;
  }
  return length;
}

namespace {

void require_utf8(std::string_view text, const char* what) {
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t length = utf8_sequence_length(text, at);
    if (length == 0) {
      throw std::invalid_argument(std::string("JSON ") + what + " is not valid UTF-8 (byte " + std::to_string(at) +
                                  ")");
    }
    at += length;
  }
}

void append_quoted(std::string& out, std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  out.push_back('"');
  for (const char c : text) {
    switch (c) {
      case '"': out.append("\\\""); break;
      case '\\': out.append("\\\\"); break;
      case '\b': out.append("\\b"); break;
      case '\f': out.append("\\f"); break;
      case '\n': out.append("\\n"); break;
      case '\r': out.append("\\r"); break;
      case '\t': out.append("\\t"); break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          const auto code = static_cast<unsigned char>(c);
          out.append("\\u00");
          out.push_back(kHex[code >> 4]);
          out.push_back(kHex[code & 0x0F]);
        } else {
          out.push_back(c);
        }
    }
  }
  out.push_back('"');
}

}  // namespace

JsonWriter::JsonWriter(int expanded_levels) : expanded_levels_(expanded_levels) {}

void JsonWriter::separate_member(OpenContainer& container) {
  if (container.members > 0) text_.push_back(',');
  if (container.expanded) {
    text_.push_back('\n');
    text_.append(2 * open_.size(), ' ');
  } else if (container.members > 0) {
    text_.push_back(' ');
  }
  ++container.members;
}

void JsonWriter::before_value() {
  if (complete_) throw std::logic_error("JsonWriter: a second top-level value");
  if (open_.empty()) return;
  OpenContainer& container = open_.back();
  if (container.is_object) {
    if (!key_written_) throw std::logic_error("JsonWriter: a value in an object needs a key first");
    key_written_ = false;
  } else {
    separate_member(container);
  }
}

void JsonWriter::after_value() {
  if (open_.empty()) {
    complete_ = true;
    text_.push_back('\n');
  }
}

JsonWriter& JsonWriter::scalar(std::string_view json_text) {
  before_value();
  text_.append(json_text);
  after_value();
  return *this;
}

JsonWriter& JsonWriter::open(bool is_object) {
  before_value();
  text_.push_back(is_object ? '{' : '[');
  const bool expanded = static_cast<int>(open_.size()) < expanded_levels_;
  open_.push_back(OpenContainer{is_object, expanded, 0});
  return *this;
}

JsonWriter& JsonWriter::close(bool is_object) {
  if (open_.empty() || open_.back().is_object != is_object) {
    throw std::logic_error(std::string("JsonWriter: ") + (is_object ? "end_object" : "end_array") +
                           " does not match the open container");
  }
  if (key_written_) throw std::logic_error("JsonWriter: a key without its value");
  const OpenContainer container = open_.back();
  open_.pop_back();
  if (container.expanded && container.members > 0) {
    text_.push_back('\n');
    text_.append(2 * open_.size(), ' ');
  }
  text_.push_back(is_object ? '}' : ']');
  after_value();
  return *this;
}

JsonWriter& JsonWriter::begin_object() { return open(true); }
JsonWriter& JsonWriter::end_object() { return close(true); }
JsonWriter& JsonWriter::begin_array() { return open(false); }
JsonWriter& JsonWriter::end_array() { return close(false); }

JsonWriter& JsonWriter::key(std::string_view name) {
  if (open_.empty() || !open_.back().is_object) throw std::logic_error("JsonWriter: a key outside an object");
  if (key_written_) throw std::logic_error("JsonWriter: two keys without a value between them");
  require_utf8(name, "key");
  separate_member(open_.back());
  append_quoted(text_, name);
  text_.append(": ");
  key_written_ = true;
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view text) {
  require_utf8(text, "string");
  before_value();
  append_quoted(text_, text);
  after_value();
  return *this;
}

JsonWriter& JsonWriter::number(double value) { return scalar(json_number(value)); }

JsonWriter& JsonWriter::number(double value, int significant_digits) {
  if (significant_digits < 1 || significant_digits > 17) {
    throw std::invalid_argument("JsonWriter: significant digits must be 1..17, not " +
                                std::to_string(significant_digits));
  }
  if (!std::isfinite(value)) return null();
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, significant_digits);
  return scalar(std::string_view(buffer, static_cast<std::size_t>(result.ptr - buffer)));
}

JsonWriter& JsonWriter::signed_integer(std::int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return scalar(std::string_view(buffer, static_cast<std::size_t>(result.ptr - buffer)));
}

JsonWriter& JsonWriter::unsigned_integer(std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return scalar(std::string_view(buffer, static_cast<std::size_t>(result.ptr - buffer)));
}

JsonWriter& JsonWriter::boolean(bool value) { return scalar(value ? "true" : "false"); }
JsonWriter& JsonWriter::null() { return scalar("null"); }

const std::string& JsonWriter::text() const {
  if (!complete_) throw std::logic_error("JsonWriter: the document is not complete");
  return text_;
}

void write_json_file(const std::filesystem::path& file, const JsonWriter& json) {
  const std::string& text = json.text();
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace excavator::program
