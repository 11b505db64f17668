#include "tools/excavator_trace/signal_selection.hpp"

#include <algorithm>

#include "firmware/program/command_line.hpp"

namespace excavator::trace {

std::string SignalSelection::every_signal_text() {
  std::string text;
  for (const MessageDescriptor& message : dbc_messages()) {
    for (const hal::protocol::SignalInfo& signal : message.signals) {
      if (!text.empty()) text += ", ";
      text.append(message.name).append(".").append(signal.name);
    }
  }
  return text;
}

SignalSelection SignalSelection::parse(std::string_view text) {
  SignalSelection selection;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view token = text.substr(start, comma - start);
    const std::size_t dot = token.find('.');
    const std::string_view message_name = dot == std::string_view::npos ? std::string_view{} : token.substr(0, dot);
    const std::string_view signal_name = dot == std::string_view::npos ? token : token.substr(dot + 1);
    bool found = false;
    const auto messages = dbc_messages();
    for (std::size_t m = 0; m < messages.size(); ++m) {
      if (!message_name.empty() && messages[m].name != message_name) continue;
      for (std::size_t s = 0; s < messages[m].signals.size(); ++s) {
        if (messages[m].signals[s].name != signal_name) continue;
        selection.chosen_.push_back(Chosen{m, s});
        found = true;
      }
    }
    if (!found) {
      throw program::UsageError("--signal: " +
                                (token.empty() ? std::string("an empty signal name")
                                               : "no signal '" + std::string(token) + "' in hal/excavator.dbc") +
                                "; its signals are " + every_signal_text());
    }
    start = comma + 1;
  }
  return selection;
}

bool SignalSelection::selects(const MessageDescriptor& message, std::size_t signal) const noexcept {
  if (chosen_.empty()) return true;
  const std::size_t index = message_index(message);
  return std::any_of(chosen_.begin(), chosen_.end(),
                     [&](const Chosen& c) { return c.message == index && c.signal == signal; });
}

bool SignalSelection::selects_any_of(const MessageDescriptor& message) const noexcept {
  if (chosen_.empty()) return true;
  const std::size_t index = message_index(message);
  return std::any_of(chosen_.begin(), chosen_.end(), [&](const Chosen& c) { return c.message == index; });
}

}  // namespace excavator::trace
