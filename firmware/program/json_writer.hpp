#pragma once
/// JSON text for the programs' result files (controller.json, plant.json, summary.json; RFC 8259).
/// Off the control path: allocates, and throws on misuse.
///
/// Layout (stable, so that two runs with equal values give equal bytes): containers nested
/// less than `expanded_levels` deep put each member on a line of its own, indented by two
/// spaces per level; deeper containers stay on one line, `{"a": 1, "b": [2, 3]}`. Empty
/// containers are `{}` and `[]`. The document ends with one newline.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace excavator::program {

/// Shortest text that reads back to the same double (std::to_chars), "null" for non-finite.
std::string json_number(double value);

/// The length (1..4) of the well-formed UTF-8 sequence that starts at text[at], or 0 when the
/// bytes there are not one (a stray continuation byte, a truncated sequence, an overlong
/// form, a UTF-16 surrogate, a code point above U+10FFFF; RFC 3629 §4). `at` < text.size().
std::size_t utf8_sequence_length(std::string_view text, std::size_t at);

class JsonWriter {
 public:
  /// `expanded_levels`: how many levels of containers, from the top, get one member per line
  /// (1: the top-level object only, as the result files have always been laid out).
  explicit JsonWriter(int expanded_levels = 1);

  /// Each of the following writes one value (or opens/closes a container) and returns *this.
  /// Misuse (a value in an object without a key, a key in an array, a close that does not
  /// match the open container, a second top-level value) throws std::logic_error: it is a
  /// programming error, never a property of the data.
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  /// A member's name; the next call writes its value. Throws std::invalid_argument when the
  /// name is not valid UTF-8.
  JsonWriter& key(std::string_view name);
  /// A string, escaped: `"` and `\` and the control characters U+0000..U+001F (as \n, \t, … or
  /// \u00XX); other characters are written as they are. Throws std::invalid_argument when
  /// `text` is not valid UTF-8 (JSON text is UTF-8, RFC 8259 §8.1).
  JsonWriter& string(std::string_view text);
  /// A double as json_number writes it: the shortest text that reads back bit for bit
  /// (-0.0 stays "-0"); NaN and ±inf, which JSON cannot carry, become null.
  JsonWriter& number(double value);
  /// A double rounded to `significant_digits` (1..17), as printf's %.Ng and an ostream's
  /// default format write it: for values whose file has always carried that rounding. Non-finite
  /// become null. Throws std::invalid_argument for a precision outside 1..17.
  JsonWriter& number(double value, int significant_digits);
  /// An integer of any width, written exactly (all 20 digits of 2^64 − 1 too).
  template <std::integral Integer>
  requires(!std::same_as<Integer, bool>) JsonWriter& integer(Integer value) {
    if constexpr (std::signed_integral<Integer>) {
      return signed_integer(static_cast<std::int64_t>(value));
    } else {
      return unsigned_integer(static_cast<std::uint64_t>(value));
    }
  }
  JsonWriter& boolean(bool value);
  JsonWriter& null();

  /// The whole document. Throws std::logic_error while a container is open or before any value.
  const std::string& text() const;

 private:
  struct OpenContainer {
    bool is_object;
    bool expanded;
    std::size_t members;
  };
  JsonWriter& signed_integer(std::int64_t value);
  JsonWriter& unsigned_integer(std::uint64_t value);
  JsonWriter& scalar(std::string_view json_text);
  void before_value();
  void after_value();
  void separate_member(OpenContainer& container);
  JsonWriter& open(bool is_object);
  JsonWriter& close(bool is_object);

  int expanded_levels_;
  std::vector<OpenContainer> open_;
  bool key_written_ = false;
  bool complete_ = false;
  std::string text_;
};

/// Writes the writer's document to `file` (created or truncated). Throws std::runtime_error
/// naming the file when it cannot be opened or written, std::logic_error when the document is
/// incomplete.
void write_json_file(const std::filesystem::path& file, const JsonWriter& json);

}  // namespace excavator::program
