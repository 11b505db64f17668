#include "hal/can/id_filter.hpp"

namespace hal::can {

IdFilter IdFilter::all() noexcept {
  IdFilter filter;
  filter.accepted_.set();
  return filter;
}

IdFilter IdFilter::none() noexcept { return IdFilter{}; }

Result<IdFilter, std::uint16_t> IdFilter::only(std::span<const std::uint16_t> ids) noexcept {
  IdFilter filter;
  for (const std::uint16_t id : ids) {
    if (id > kMaxStandardId) return Failure{id};
    filter.accepted_.set(id);
  }
  return filter;
}

}  // namespace hal::can
