#include <limits>

#include "hal/link/receive_verdict.hpp"

namespace hal::link {

void count(std::uint32_t& counter) {
  if (counter != std::numeric_limits<std::uint32_t>::max()) ++counter;
}

void add(std::uint32_t& counter, std::uint32_t amount) {
  counter = amount > std::numeric_limits<std::uint32_t>::max() - counter ? std::numeric_limits<std::uint32_t>::max()
                                                                         : counter + amount;
}

std::uint32_t RejectionCounters::total() const {
  const std::uint64_t sum = std::uint64_t{bad_crc} + bad_counter + wrong_length + out_of_range + foreign_id;
  return sum > std::numeric_limits<std::uint32_t>::max() ? std::numeric_limits<std::uint32_t>::max()
                                                         : static_cast<std::uint32_t>(sum);
}

}  // namespace hal::link
