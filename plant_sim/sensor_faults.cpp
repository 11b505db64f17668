#include "plant_sim/sensor_faults.hpp"

#include <charconv>
#include <stdexcept>
#include <string>

namespace excavator::plant {

namespace {

std::uint64_t whole_number(std::string_view text, const char* what) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size()) {
    throw std::invalid_argument(std::string(what) + " must be a whole number of subintervals (got \"" +
                                std::string(text) + "\")");
  }
  return value;
}

}  // namespace

SensorFaults parse_sensor_silence(std::string_view text, SensorFaults faults) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    throw std::invalid_argument("must be AFTER:COUNT, subintervals after the first command and how many (got \"" +
                                std::string(text) + "\")");
  }
  faults.silence_after_subintervals = whole_number(text.substr(0, colon), "AFTER");
  faults.silence_subintervals = whole_number(text.substr(colon + 1), "COUNT");
  if (faults.silence_subintervals == 0) throw std::invalid_argument("COUNT must be at least 1");
  return faults;
}

}  // namespace excavator::plant
