#pragma once
/// The state of a live bus as `excavator-trace monitor`
/// shows it: per DBC message the last values E2E accepted, the verdict of its last frame and
/// the count of every verdict, its frames and its rate; per frame that is no DBC message (by
/// identifier and kind) its last frame and rate. Frames are judged by the same FrameAnalyser as
/// `decode` (hal/protocol's E2E receiver, max_delta_counter 1, no timeout), so a live bus reads
/// as its log would. Knows no socket: the command feeds it (monitor_command.cpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hal/can/logged_frame.hpp"
#include "tools/excavator_trace/frame_analysis.hpp"
#include "tools/excavator_trace/message_catalogue.hpp"
#include "tools/excavator_trace/trace_statistics.hpp"

namespace excavator::trace {

/// What the header of a snapshot says about the capture.
struct MonitorCaptureCounts {
  std::uint64_t kernel_drops = 0;  ///< frames the kernel dropped from the full receive queue
  bool fd_frames_enabled = true;   ///< false: the kernel delivers no CAN FD frames to us
};

class BusMonitor {
 public:
  /// Allocates the rows of the DBC messages.
  BusMonitor();

  /// Counts one received frame. O(DLC) for DBC messages; O(log kMaxForeignRows) for others,
  /// which allocate when their identifier is seen first.
  void add(const hal::can::LoggedFrame& frame);

  /// Writes the table of everything seen so far: a header line ("IFACE at T s: N frames, …"),
  /// the column names, then one row per signal of each message seen (DBC order) and one per
  /// other identifier. Rates are the frames since the last snapshot divided by `interval_s`
  /// (the monitor's own clock; 0 for interval_s ≤ 0); then a new interval starts. `line_end`
  /// ends every line ("\n", or "\x1b[K\n" to clear the rest of a terminal line). Throws
  /// nothing but what `out` throws.
  void write_snapshot(std::ostream& out, std::string_view interface_name, double elapsed_s, double interval_s,
                      const MonitorCaptureCounts& capture, std::string_view line_end);

  /// Identifiers that are no DBC message with a row of their own; the frames of any further
  /// ones share one row ("other"), so that a bus full of strangers cannot grow the table.
  static constexpr std::size_t kMaxForeignRows = 64;

 private:
  struct MessageRow {
    bool seen = false;
    std::uint64_t frames = 0;
    std::uint64_t interval_frames = 0;
    std::array<std::uint64_t, kE2eStatusCount> e2e{};
    std::uint64_t lost_frames = 0;
    std::optional<E2eVerdict> last_verdict;
    /// The frame E2E last accepted (ok, ok_some_lost, initial), decoded: what a receiver uses.
    std::optional<AnalysedFrame> last_accepted;
  };
  struct ForeignRow {
    std::string id;     ///< "0x123", "0x1ABCDE12", "0x20000080"
    std::string label;  ///< message_label(): "foreign", "error"
    std::uint64_t frames = 0;
    std::uint64_t interval_frames = 0;
    std::string last_frame;  ///< candump text ("123#DEADBEEF", "123#R", "123##1AABB")
  };
  using ForeignKey = std::pair<int, std::uint32_t>;  // kind rank × 2 + extended, identifier

  FrameAnalyser analyser_;
  std::vector<MessageRow> messages_;  ///< one per DBC message, dbc_messages() order
  std::map<ForeignKey, ForeignRow> foreign_;
  ForeignRow other_foreign_;
  std::uint64_t frames_ = 0;
  std::uint64_t foreign_frames_ = 0;
};

}  // namespace excavator::trace
