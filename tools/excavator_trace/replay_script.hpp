#pragma once
/// A recorded dig split for replaying it into one node (excavator-trace replay,
/// docs/TRACES.md): the frames the node itself sent, to compare with, and the frames of the
/// other side, to feed it, each with the moment it may reach the node.
///
/// Who sent what is told by the identifier (hal/excavator.dbc: the controller sends SYNC,
/// CylinderCommand and ControllerStatus, the plant the two encoder frames, BucketForce and
/// PlantStatus). A frame with one of the node's identifiers that the node cannot have sent,
/// because its E2E CRC is wrong, or its alive counter does not step by one from the node's
/// previous frame of that stream, or it is a byte-exact copy of an earlier frame whose counter
/// only happens to fit (the node's real frame with that counter follows), is a third node's (a
/// corrupted copy or a replay, as tests/hil/inject_bad_frames.py makes them): neither compared
/// nor fed, since the node never receives its own identifiers.
///
/// When a fed frame is released (docs/TRACES.md, "When the node sees a frame"):
///   lockstep: after the node has sent as many of its own frames as the log holds before it
///             (it may have been an answer to them); in a log on the machine's time, a SYNC
///             with a tick above 0 together with the command before it, since the controller
///             sends a sample period's SYNCs in the same bus call as the command and the
///             recorder only sorted them into the subintervals they ask for;
///   realtime: at its recorded time (the node's clock is anchored to the recorded times of
///             its own frames, replay_clock.hpp).
/// Frames of the other side recorded before the node's first frame are not fed: the node was
/// not listening yet.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hal/can/can_frame.hpp"
#include "hal/can/logged_frame.hpp"
#include "tools/excavator_trace/trace_reader.hpp"

namespace excavator::trace {

enum class ReplayNode { controller, plant };
enum class TraceMode { lockstep, realtime };

[[nodiscard]] const char* to_string(ReplayNode node) noexcept;
[[nodiscard]] const char* to_string(TraceMode mode) noexcept;

/// One frame as the log holds it, with its line for messages.
struct RecordedFrame {
  hal::can::LoggedFrame frame;
  std::size_t line = 0;
};

/// A frame of the other side, to be scripted into the node's bus.
struct FedFrame {
  hal::can::CanFrame frame;
  std::uint64_t after_own_frames = 0;  ///< lockstep: released once the node sent this many frames
  std::int64_t recorded_ns = 0;        ///< realtime: released at this recorded time
};

struct ReplayScript {
  TraceMode mode = TraceMode::lockstep;
  /// A lockstep log stamped with the machine's time (SYNC k at t0 + k subintervals), whose
  /// recorder sorted the SYNCs into their subintervals; else the bus's own order.
  bool machine_time = false;
  /// The node's own frames per identifier, in log order: what the replay must reproduce.
  std::map<std::uint16_t, std::vector<RecordedFrame>> own_streams;
  std::size_t own_frames = 0;
  /// The recorded time of the node's first frame (the replay's clock starts near it).
  std::int64_t first_own_ns = 0;
  std::vector<FedFrame> fed;
  /// Frames with the node's identifiers it cannot have sent (see the top of this file).
  std::size_t third_party_frames = 0;
  /// Frames of the other side recorded before the node's first frame (not fed).
  std::size_t before_node_frames = 0;
  /// Frames no node of this bus sends: extended, remote, error and CAN FD frames (not fed).
  std::size_t not_replayable_frames = 0;
};

/// The identifiers `node` sends, in ascending order.
[[nodiscard]] const std::vector<std::uint16_t>& own_identifiers(ReplayNode node);

/// Reads the whole log and splits it for `node`. Throws TraceInputError ("SOURCE:LINE: …") at
/// a malformed line, and TraceInputError naming the source when the log holds no frame of
/// the node, none of the other side, or neither a SYNC (lockstep) nor a CylinderCommand
/// (real time), so that the mode cannot be told.
[[nodiscard]] ReplayScript read_replay_script(TraceReader& reader, ReplayNode node);

}  // namespace excavator::trace
