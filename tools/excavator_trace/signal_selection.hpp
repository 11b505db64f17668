#pragma once
/// The signals a command keeps (--signal), named as in
/// hal/excavator.dbc: "Theta2" (that signal in every message that has one of that name: FaultCode
/// is in both status messages) or "Message.Signal" ("PlantStatus.FaultCode").
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "tools/excavator_trace/message_catalogue.hpp"

namespace excavator::trace {

class SignalSelection {
 public:
  /// Every signal.
  SignalSelection() = default;

  /// The signals of `text`, comma separated ("Theta2,EncoderBucket.Theta4"). Throws
  /// program::UsageError naming the unknown or empty name and listing every signal of the DBC
  /// (as Message.Signal). Allocates; O(names × signals of the DBC).
  [[nodiscard]] static SignalSelection parse(std::string_view text);

  /// True when every signal is kept, or signal `signal` (an index into message.signals) is one
  /// of the list. O(list length).
  [[nodiscard]] bool selects(const MessageDescriptor& message, std::size_t signal) const noexcept;
  /// True when any signal of `message` is kept. O(list length).
  [[nodiscard]] bool selects_any_of(const MessageDescriptor& message) const noexcept;

  [[nodiscard]] bool selects_all() const noexcept { return chosen_.empty(); }

  /// Every signal of the DBC as "Message.Signal", comma separated, in DBC order.
  [[nodiscard]] static std::string every_signal_text();

 private:
  struct Chosen {
    std::size_t message = 0;  ///< index into dbc_messages()
    std::size_t signal = 0;   ///< index into that message's signals
  };
  std::vector<Chosen> chosen_;
};

}  // namespace excavator::trace
