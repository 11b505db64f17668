#include "firmware/config/config_text_limits.hpp"

#include <cstdint>
#include <string>

#include "firmware/config/config_file.hpp"

namespace excavator::config {
namespace {

// Length of the UTF-8 sequence that starts at text[at], or 0 if it is not a valid one
// (RFC 3629: no overlong forms, no surrogates U+D800..U+DFFF, nothing above U+10FFFF).
std::size_t utf8_sequence_length(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return at + i < text.size() ? static_cast<std::uint8_t>(text[at + i]) : 0U; };
  const auto continuation = [&](std::size_t i, unsigned low = 0x80U, unsigned high = 0xBFU) {
    const unsigned b = byte(i);
    return b >= low && b <= high;
  };
  const unsigned lead = byte(0);
  if (lead < 0x80U) return 1;
  if (lead >= 0xC2U && lead <= 0xDFU) return continuation(1) ? 2 : 0;
  if (lead >= 0xE0U && lead <= 0xEFU) {
    const unsigned low = lead == 0xE0U ? 0xA0U : 0x80U;   // overlong below U+0800
    const unsigned high = lead == 0xEDU ? 0x9FU : 0xBFU;  // surrogates
    return continuation(1, low, high) && continuation(2) ? 3 : 0;
  }
  if (lead >= 0xF0U && lead <= 0xF4U) {
    const unsigned low = lead == 0xF0U ? 0x90U : 0x80U;   // overlong below U+10000
    const unsigned high = lead == 0xF4U ? 0x8FU : 0xBFU;  // above U+10FFFF
    return continuation(1, low, high) && continuation(2) && continuation(3) ? 4 : 0;
  }
  return 0;
}

// "0xFF".
std::string hex_byte(unsigned char byte) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  return std::string("0x") + kHex[byte >> 4U] + kHex[byte & 0xFU];
}

enum class Mode { normal, comment, basic_string, literal_string, multiline_basic_string, multiline_literal_string };

class Scanner {
 public:
  Scanner(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  void run() {
    while (at_ < text_.size()) {
      const std::size_t length = utf8_sequence_length(text_, at_);
      const auto byte = static_cast<unsigned char>(text_[at_]);
      if (length == 0) fail("not valid UTF-8 (byte " + hex_byte(byte) + ")");
      if (length == 1) {
        if ((byte < 0x20U && byte != '\t' && byte != '\n' && byte != '\r') || byte == 0x7FU) {
          fail("a control character (byte " + hex_byte(byte) +
               "); TOML allows only tab, line feed and carriage return");
        }
        ascii(text_[at_]);
      } else if (mode_ != Mode::comment) {
        fail("a non-ASCII character outside a comment (keys and values are ASCII; only comments may hold others)");
      }
      at_ += length;
      ++column_;
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError("",
                      std::string(source_) + ":" + std::to_string(line_) + ":" + std::to_string(column_) + ": " + what);
  }

  [[nodiscard]] bool starts_with(std::string_view prefix) const { return text_.substr(at_).starts_with(prefix); }

  // Skips the two further delimiter characters of `"""` or `'''`.
  void skip_two() {
    at_ += 2;
    column_ += 2;
  }

  void new_line() {
    ++line_;
    column_ = 0;  // run() counts the '\n' itself
    line_start_ = true;
    dots_in_key_ = 0;
  }

  void ascii(char c) {
    switch (mode_) {
      case Mode::comment:
        if (c == '\n') {
          mode_ = Mode::normal;
          new_line();
        }
        return;
      case Mode::basic_string:
      case Mode::multiline_basic_string: string_character(c, '"'); return;
      case Mode::literal_string:
      case Mode::multiline_literal_string: string_character(c, '\''); return;
      case Mode::normal: normal_character(c); return;
    }
  }

  void string_character(char c, char quote) {
    const bool multiline = mode_ == Mode::multiline_basic_string || mode_ == Mode::multiline_literal_string;
    if (c == '\n') {
      // A one-line string cannot span lines: the parser reports it; the scan goes on outside.
      if (!multiline) mode_ = Mode::normal;
      escaped_ = false;
      new_line();
      return;
    }
    if (escaped_) {
      escaped_ = false;
      return;
    }
    if (c == '\\' && quote == '"') {
      escaped_ = true;
      return;
    }
    if (c != quote) return;
    if (!multiline) {
      mode_ = Mode::normal;
    } else if (starts_with(quote == '"' ? "\"\"\"" : "'''")) {
      skip_two();
      mode_ = Mode::normal;
    }
  }

  void normal_character(char c) {
    const bool was_line_start = line_start_;
    if (c != ' ' && c != '\t' && c != '\r') line_start_ = false;
    switch (c) {
      case '\n': new_line(); return;
      case '#': mode_ = Mode::comment; return;
      case '"':
      case '\'':
        if (starts_with(c == '"' ? "\"\"\"" : "'''")) {
          skip_two();
          mode_ = c == '"' ? Mode::multiline_basic_string : Mode::multiline_literal_string;
        } else {
          mode_ = c == '"' ? Mode::basic_string : Mode::literal_string;
        }
        return;
      case '.':
        if (++dots_in_key_ >= kMaxDottedKeyParts) {
          fail("a dotted key of more than " + std::to_string(kMaxDottedKeyParts) + " parts");
        }
        return;
      case '[':
      case '{':
        dots_in_key_ = 0;
        if (c == '[' && was_line_start && depth_ == 0) count_definition();
        if (++depth_ > kMaxNestingDepth) {
          fail("more than " + std::to_string(kMaxNestingDepth) + " brackets or braces open at once");
        }
        return;
      case ']':
      case '}':
        dots_in_key_ = 0;
        if (depth_ > 0) --depth_;
        return;
      case '=':
        dots_in_key_ = 0;
        count_definition();
        return;
      case ',': dots_in_key_ = 0; return;
      default: return;
    }
  }

  void count_definition() {
    if (++definitions_ > kMaxKeyDefinitions) {
      fail("more than " + std::to_string(kMaxKeyDefinitions) + " keys and table headers");
    }
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t at_ = 0;
  std::size_t line_ = 1;
  std::size_t column_ = 1;
  Mode mode_ = Mode::normal;
  bool escaped_ = false;
  bool line_start_ = true;
  std::size_t dots_in_key_ = 0;
  std::size_t depth_ = 0;
  std::size_t definitions_ = 0;
};

}  // namespace

void check_config_text_limits(std::string_view text, std::string_view source) {
  if (text.size() > kMaxConfigFileBytes) {
    throw ConfigError("", std::string(source) + ": " + std::to_string(text.size()) +
                              " bytes; a configuration file is at most " + std::to_string(kMaxConfigFileBytes) +
                              " bytes (1 MiB)");
  }
  Scanner(text, source).run();
}

}  // namespace excavator::config
