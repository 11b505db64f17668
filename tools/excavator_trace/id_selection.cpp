#include "tools/excavator_trace/id_selection.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "firmware/program/command_line.hpp"

namespace excavator::trace {

IdSelection IdSelection::parse(std::string_view text) {
  IdSelection selection;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string_view token = text.substr(start, comma - start);
    std::string quoted(1, '\'');
    quoted.append(token).append(1, '\'');
    if (token.size() > 2 && token[0] == '0' && (token[1] == 'x' || token[1] == 'X')) token.remove_prefix(2);
    if (token.empty() || token.size() > 8 || !std::all_of(token.begin(), token.end(), [](char c) {
          return std::isxdigit(static_cast<unsigned char>(c)) != 0;
        })) {
      throw program::UsageError("--id takes hexadecimal CAN identifiers separated by commas (got " + quoted + ")");
    }
    const auto id = static_cast<std::uint32_t>(std::stoul(std::string(token), nullptr, 16));
    if (id > hal::can::kMaxExtendedId) {
      throw program::UsageError("--id " + quoted + " is above 1FFFFFFF, the largest CAN identifier");
    }
    selection.ids_.push_back(id);
    start = comma + 1;
  }
  return selection;
}

bool IdSelection::selects(const hal::can::LoggedFrame& frame) const noexcept {
  if (ids_.empty()) return true;
  if (frame.type == hal::can::LoggedFrameType::error) return false;
  return std::find(ids_.begin(), ids_.end(), frame.id) != ids_.end();
}

}  // namespace excavator::trace
