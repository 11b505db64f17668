#pragma once
/// The CSV files the programs write for people and tools (the nodes' logs): a header naming
/// every column, one record per line, numbers with 17 significant digits so that a double read
/// back is the one written. Off the control path: allocates, does I/O, throws
/// std::runtime_error naming the file (and the line, when reading) on failure.
#include <cstddef>
#include <filesystem>
#include <fstream>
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

/// Every data row of `file` (after its header) as numbers; each row must have `columns` cells,
/// each a number (strtod), else the error names the file, the line and the cell.
[[nodiscard]] std::vector<std::vector<double>> read_csv(const std::filesystem::path& file, std::size_t columns);

}  // namespace excavator::program
