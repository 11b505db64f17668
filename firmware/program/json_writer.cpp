#include "firmware/program/json_writer.hpp"

#include <charconv>
#include <cmath>

namespace excavator::program {

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace excavator::program
