#include "firmware/program/csv_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace excavator::program {

CsvWriter::CsvWriter(const std::filesystem::path& file) : file_(file), out_(file) {
  if (!out_) throw std::runtime_error("cannot write " + file.string());
}

void CsvWriter::header(const char* text) { out_ << text << '\n'; }

void CsvWriter::value(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  out_ << (first_ ? "" : ",") << buffer;
  first_ = false;
}

void CsvWriter::end_row() {
  out_ << '\n';
  first_ = true;
}

void CsvWriter::close() {
  out_.close();
  if (!out_) throw std::runtime_error("cannot write " + file_.string());
}

namespace {

// The cells of one line, split at every ',' ("1,,2," has four cells, two of them empty).
std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

std::string format_limit(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace

std::vector<std::vector<double>> read_csv(const std::filesystem::path& file, std::size_t columns,
                                          std::span<const CsvIntegerColumn> integer_columns) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::string header_line;
  std::getline(in, header_line);
  const std::vector<std::string_view> header = split_cells(header_line);
  std::vector<const CsvIntegerColumn*> integer_rule(columns, nullptr);
  for (const CsvIntegerColumn& c : integer_columns) {
    if (c.index < columns) integer_rule[c.index] = &c;
  }
  std::vector<std::vector<double>> rows;
  std::string line;
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(line_number) + ": ";
    const std::vector<std::string_view> cells = split_cells(line);
    if (cells.size() != columns) {
      throw std::runtime_error(where + std::to_string(cells.size()) + " columns, expected " + std::to_string(columns));
    }
    std::vector<double> row;
    row.reserve(columns);
    for (std::size_t i = 0; i < columns; ++i) {
      const std::string_view cell = cells[i];
      const std::string column = "column " + std::to_string(i + 1) +
                                 (i < header.size() && !header[i].empty() ? " (" + std::string(header[i]) + ")" : "");
      double v = 0.0;
      const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (error != std::errc() || end != cell.data() + cell.size() || cell.empty()) {
        throw std::runtime_error(where + column + ": not a number: '" + std::string(cell) + "'");
      }
      if (const CsvIntegerColumn* rule = integer_rule[i]) {
        if (!(v >= rule->min && v <= rule->max) || v != std::floor(v)) {
          throw std::runtime_error(where + column + ": '" + std::string(cell) + "' is not a whole number in [" +
                                   format_limit(rule->min) + ", " + format_limit(rule->max) + "]");
        }
      }
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  if (in.bad()) throw std::runtime_error("cannot read " + file.string());
  return rows;
}

}  // namespace excavator::program
