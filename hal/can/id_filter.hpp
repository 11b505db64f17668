#pragma once
/// Which 11-bit identifiers a bus endpoint accepts.
///
/// A receiver names the identifiers it expects (on SocketCAN, a CAN_RAW_FILTER of exactly
/// those); everything else never reaches it. One bit per possible identifier (2048 bits,
/// 256 bytes, no heap) makes the test O(1) on the receive path and the filter a plain value.
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>

#include "hal/can/can_frame.hpp"
#include "hal/can/result.hpp"

namespace hal::can {

class IdFilter {
 public:
  /// Accepts every standard identifier (a bus monitor, a recorder).
  [[nodiscard]] static IdFilter all() noexcept;
  /// Accepts nothing: an endpoint that only sends.
  [[nodiscard]] static IdFilter none() noexcept;
  /// Accepts exactly `ids` (duplicates are harmless). Fails with the first identifier above
  /// kMaxStandardId, which no classical standard frame can carry. O(ids.size()); no heap.
  [[nodiscard]] static Result<IdFilter, std::uint16_t> only(std::span<const std::uint16_t> ids) noexcept;
  [[nodiscard]] static Result<IdFilter, std::uint16_t> only(std::initializer_list<std::uint16_t> ids) noexcept {
    return only(std::span<const std::uint16_t>(ids.begin(), ids.size()));
  }

  /// True when a frame with this identifier passes. O(1).
  [[nodiscard]] bool accepts(std::uint16_t id) const noexcept { return id <= kMaxStandardId && accepted_[id]; }
  /// Number of accepted identifiers, 0 .. 2048.
  [[nodiscard]] std::size_t accepted_count() const noexcept { return accepted_.count(); }
  [[nodiscard]] bool accepts_all() const noexcept { return accepted_.all(); }

  friend bool operator==(const IdFilter&, const IdFilter&) = default;

 private:
  std::bitset<kMaxStandardId + 1U> accepted_;
};

}  // namespace hal::can
