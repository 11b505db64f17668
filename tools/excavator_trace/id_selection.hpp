#pragma once
/// The identifiers a command keeps (--id).
#include <cstdint>
#include <string_view>
#include <vector>

#include "hal/can/logged_frame.hpp"

namespace excavator::trace {

class IdSelection {
 public:
  /// Every frame.
  IdSelection() = default;

  /// The identifiers of `text`: hexadecimal, "0x" optional, comma separated ("0x181,182").
  /// Throws program::UsageError naming the bad token for anything else, or an identifier
  /// above 1FFFFFFF.
  [[nodiscard]] static IdSelection parse(std::string_view text);

  /// True when every frame is kept, or `frame`'s identifier is one of the list (standard or
  /// extended, any kind but error frames, whose identifier is no address). O(list length).
  [[nodiscard]] bool selects(const hal::can::LoggedFrame& frame) const noexcept;

  [[nodiscard]] bool selects_all() const noexcept { return ids_.empty(); }

 private:
  std::vector<std::uint32_t> ids_;
};

}  // namespace excavator::trace
