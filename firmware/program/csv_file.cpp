#include "firmware/program/csv_file.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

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

std::vector<std::vector<double>> read_csv(const std::filesystem::path& file, std::size_t columns) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str()) {
        throw std::runtime_error(file.string() + ":" + std::to_string(line_number) + ": not a number: '" + cell + "'");
      }
      row.push_back(v);
    }
    if (row.size() != columns) {
      throw std::runtime_error(file.string() + ":" + std::to_string(line_number) + ": " + std::to_string(row.size()) +
                               " columns, expected " + std::to_string(columns));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace excavator::program
