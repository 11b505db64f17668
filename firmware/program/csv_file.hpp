#pragma once
/// The CSV files the programs write for people and tools (the nodes' logs): a header naming
/// every column, one record per line, numbers with 17 significant digits so that a double read
/// back is the one written. Off the control path: allocates, does I/O, throws
/// std::runtime_error naming the file (and the line, when reading) on failure.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <span>
#include <vector>

namespace excavator::program {

class CsvWriter {
 public:
  /// Opens `file` for writing (truncates). Throws when it cannot.
  explicit CsvWriter(const std::filesystem::path& file);
  void header(const char* text);
  void value(double v);
  void end_row();
  /// Flushes and closes; throws if anything could not be written.
  void close();

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  bool first_ = true;
};

/// A column whose cells must be whole numbers within [min, max]: the reader checks them, so
/// that the caller's conversion to an integer type is defined (NaN, inf or 1e300 cast to an
/// integer is undefined behaviour). `index` counts from 0.
struct CsvIntegerColumn {
  std::size_t index = 0;
  double min = 0.0;
  double max = 0.0;
};

/// Largest magnitude a double holds every integer up to (2^53): the range of a 64-bit count
/// or time written through CsvWriter::value.
inline constexpr double kCsvExactIntegerLimit = 9007199254740992.0;

/// Every data row of `file` (after its header) as numbers. Each row must have `columns` cells,
/// each a whole number in the text CsvWriter writes (decimal or exponent form, "nan", "inf";
/// nothing after it), and the cells of `integer_columns` whole numbers in their ranges; else
/// the error names the file, the line, the column (number and header name) and the cell.
[[nodiscard]] std::vector<std::vector<double>> read_csv(const std::filesystem::path& file, std::size_t columns,
                                                        std::span<const CsvIntegerColumn> integer_columns = {});

}  // namespace excavator::program
