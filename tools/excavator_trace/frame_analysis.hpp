#pragma once
/// What one logged frame means for the bus protocol:
/// which DBC message it is, the E2E verdict the firmware's receiver gives it, and its signals.
///
/// The verdicts come from hal/protocol's E2eReceiver, one per message ID, configured as the
/// firmware's receivers are except for time: max_delta_counter 1 (no lost frame tolerated)
/// and no timeout (a log has gaps a live receiver would time out on; the verdict is about the
/// sequence of frames). Frames in log order; a trace of several interfaces is judged as one bus.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hal/can/logged_frame.hpp"
#include "hal/protocol/e2e_receiver.hpp"
#include "tools/excavator_trace/message_catalogue.hpp"

namespace excavator::trace {

struct E2eVerdict {
  hal::protocol::E2eStatus status = hal::protocol::E2eStatus::wrong_length;
  /// The frame's alive counter (0 for a payload shorter than 2 bytes).
  std::uint8_t counter = 0;
  /// Frames missing before this one by the counter (wrong_sequence, ok_some_lost); else 0.
  unsigned lost_frames = 0;
};

/// "ok", "initial", "repeated", "bad_crc", "wrong_length", "wrong_sequence(lost=2)": no
/// spaces, so that a table row splits at its blanks.
[[nodiscard]] std::string verdict_text(const E2eVerdict& verdict);

struct AnalysedFrame {
  /// The DBC message, or nullptr for a frame that is none (foreign ID, extended, remote,
  /// error or FD frame).
  const MessageDescriptor* message = nullptr;
  /// Set for DBC messages.
  std::optional<E2eVerdict> e2e;
  /// Set for DBC messages of the right length (also when E2E rejected them: for diagnosis).
  std::optional<DecodedPayload> decoded;
  /// The decoded values break their DBC limits (or an enum value has no VAL_ entry).
  [[nodiscard]] bool out_of_range() const noexcept {
    return decoded && decoded->result.status == hal::protocol::CodecStatus::out_of_range;
  }
};

/// Judges the frames of one log in order. Allocates once, at construction.
class FrameAnalyser {
 public:
  FrameAnalyser();

  /// Analyses the next frame of the log and advances that message's E2E state. O(DLC).
  [[nodiscard]] AnalysedFrame analyse(const hal::can::LoggedFrame& frame);

 private:
  std::vector<hal::protocol::E2eReceiver> receivers_;  ///< one per DBC message, dbc_messages() order
};

}  // namespace excavator::trace
