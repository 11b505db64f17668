#include "tools/excavator_trace/frame_analysis.hpp"

#include "hal/protocol/e2e_frame.hpp"

namespace excavator::trace {

namespace protocol = hal::protocol;

std::string verdict_text(const E2eVerdict& verdict) {
  std::string text(protocol::to_string(verdict.status));
  if (verdict.lost_frames > 0) text.append("(lost=").append(std::to_string(verdict.lost_frames)).append(")");
  return text;
}

FrameAnalyser::FrameAnalyser() {
  for (const MessageDescriptor& message : dbc_messages()) {
    receivers_.emplace_back(protocol::E2eReceiverConfig{message.e2e_data_id, message.dlc, 1, 0});
  }
}

AnalysedFrame FrameAnalyser::analyse(const hal::can::LoggedFrame& frame) {
  AnalysedFrame analysed;
  analysed.message = find_message(frame);
  if (analysed.message == nullptr) return analysed;
  protocol::E2eReceiver& receiver = receivers_[message_index(*analysed.message)];
  const std::span<const std::uint8_t> payload = frame.payload();
  const std::uint8_t last_counter = receiver.last_counter();
  E2eVerdict verdict;
  verdict.status = receiver.check(payload, 0);
  verdict.counter = protocol::e2e_counter(payload);
  if (verdict.status == protocol::E2eStatus::wrong_sequence || verdict.status == protocol::E2eStatus::ok_some_lost) {
    const unsigned step =
        (unsigned{verdict.counter} + protocol::kE2eCounterModulo - last_counter) % protocol::kE2eCounterModulo;
    verdict.lost_frames = step - 1U;
  }
  analysed.e2e = verdict;
  if (payload.size() == analysed.message->dlc) analysed.decoded = analysed.message->decode(payload);
  return analysed;
}

}  // namespace excavator::trace
