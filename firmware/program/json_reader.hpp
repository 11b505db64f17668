#pragma once
/// Reading JSON (RFC 8259) back: the result files of one program read by another
/// (controller.json by excavator-hil-report). Strict: exactly the RFC's grammar, UTF-8 only,
/// no duplicate member names, no trailing commas, comments or NaN. Off the control path
/// (allocates, does I/O).
///
/// Every error is a JsonError whose text says where and what was expected, in one of two forms:
///   syntax:  "FILE:LINE:COLUMN: expected …, got …"            (columns count bytes from 1)
///   content: "FILE: member PATH: expected …, got … (line L, column C)"  (PATH like loop.ticks)
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "firmware/program/json_writer.hpp"

namespace excavator::program {

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bounds checked before the work they guard: the size before anything is read, the depth
/// before the parser descends into a nested array or object (so a hostile file cannot
/// exhaust the stack).
struct JsonLimits {
  std::size_t max_bytes = std::size_t{16} << 20;  ///< far above any result file (a few kB)
  std::size_t max_depth = 64;                     ///< nested arrays/objects; the top level is depth 1
};

/// One parsed value. Object members keep their order in the text. Each value knows where it
/// stood (file, line, column, member path), so typed access can say precisely what is wrong.
class JsonValue {
 public:
  enum class Kind { null, boolean, number, string, array, object };
  using Members = std::vector<std::pair<std::string, JsonValue>>;

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::null; }

  /// Typed access: each throws JsonError (content form) when the value is of another kind.
  bool as_bool() const;
  /// Any number, as the nearest double (the parser refused numbers beyond a double's range).
  double as_double() const;
  /// A number that must be a whole number in 0..2^64−1 (as_uint64) or −2^63..2^63−1 (as_int64),
  /// returned exactly: integer text is converted digit by digit, never through a double; text
  /// with a fraction or an exponent (2.0, 1e3) is accepted when its value is whole and in
  /// range. Throws JsonError for 1.5, -1 (unsigned), 1e300 or 18446744073709551616.
  std::uint64_t as_uint64() const;
  std::int64_t as_int64() const;
  const std::string& as_string() const;
  const std::vector<JsonValue>& as_array() const;
  const Members& as_object() const;

  /// The member `name` of this object. Throws JsonError when this is not an object or has no
  /// such member.
  const JsonValue& member(std::string_view name) const;
  /// The member `name`, or nullptr when absent. Throws JsonError when this is not an object.
  const JsonValue* find(std::string_view name) const;

  /// The number exactly as it stood in the text (for a number; empty otherwise).
  const std::string& number_text() const { return text_; }
  /// Where the value stood: its file, its member path ("" for the top level, "loop.ticks",
  /// "error_norm_over_n_rad[2]"), and the line and column (from 1) of its first byte.
  const std::string& source() const { return *source_; }
  const std::string& path() const { return path_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }

  /// "a string", "an object", "the number 1.5", … for messages.
  std::string describe() const;
  /// Throws JsonError "SOURCE: member PATH: expected EXPECTED, got DESCRIBE() (line, column)".
  [[noreturn]] void fail_expected(std::string_view expected) const;

 private:
  friend class JsonParser;
  Kind kind_ = Kind::null;
  bool boolean_ = false;
  double number_ = 0.0;
  std::string text_;  // a string's value, or a number's literal text
  std::vector<JsonValue> elements_;
  Members members_;
  std::shared_ptr<const std::string> source_;
  std::string path_;
  std::size_t line_ = 0;
  std::size_t column_ = 0;
};

/// Parses `text` (a whole document: one value, whitespace around it). `source_name` is the
/// file name the errors begin with. Throws JsonError naming line and column and what was
/// expected, for a syntax error, a document larger than limits.max_bytes, nesting deeper than
/// limits.max_depth, a number outside a double's range, invalid UTF-8, a lone UTF-16
/// surrogate escape or a duplicate member name.
JsonValue parse_json(std::string_view text, std::string_view source_name, const JsonLimits& limits = {});

/// Reads and parses `file`. Throws JsonError as parse_json does (and for a file larger than
/// limits.max_bytes, before reading it), std::runtime_error naming the file when it cannot be read.
JsonValue read_json_file(const std::filesystem::path& file, const JsonLimits& limits = {});

/// Writes a parsed value back through `out` (inside an object: after out.key()). Integers
/// written as integers stay exact; other numbers are written as JsonWriter::number writes
/// them, which reproduces any text JsonWriter wrote.
void write_json_value(JsonWriter& out, const JsonValue& value);

}  // namespace excavator::program
