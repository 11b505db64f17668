#pragma once
/// The frames of a candump log, line by line, through
/// the one reader of the format (hal/can/candump_log).
#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>

#include "hal/can/logged_frame.hpp"

namespace excavator::trace {

/// A line of the log that is no candump log line: what() is "SOURCE:LINE: column C: reason".
class TraceInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TraceReader {
 public:
  /// Reads `in`, named `source` in messages ("<stdin>" for standard input).
  TraceReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  /// The next frame into `frame`; false at the end of the log. Blank lines are skipped (they
  /// hold no frame). Throws TraceInputError for a malformed line and std::runtime_error when
  /// reading fails.
  bool next(hal::can::LoggedFrame& frame);

  /// 1-based number of the line last read.
  [[nodiscard]] std::size_t line_number() const noexcept { return line_number_; }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }

 private:
  std::istream& in_;
  std::string source_;
  std::string line_;
  std::size_t line_number_ = 0;
};

}  // namespace excavator::trace
