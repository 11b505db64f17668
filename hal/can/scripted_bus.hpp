#pragma once
/// A CAN bus whose traffic is a script: one node under test sends, and receives what a recorded
/// trace says its peers sent, in the recorded order, on a virtual clock. For replaying a trace
/// into one node (excavator-trace replay, docs/TRACES.md): no socket, no thread, no sleeping.
///
/// Each scripted frame is released to the node when two conditions hold: the node has sent at
/// least `after_sent_frames` frames (causality: the peer's frame answered them), and the virtual
/// clock has reached `not_before_ns` (timing: the frame was on the bus only then). Released
/// frames are handed out in script order; a frame the node's filter does not accept is passed
/// over without a count, as a kernel filter would. Every frame the node sends is kept, stamped
/// with the virtual clock.
///
/// Waiting: wait_readable() never blocks. It reports `readable` when a released frame waits,
/// moves the clock to the next frame released by time within the timeout, or else moves the
/// clock by the whole timeout and reports `timeout`: the node waited for an answer the trace
/// does not hold yet, exactly as long as it was prepared to.
///
/// Memory: script() and the constructor allocate (start-up); send, receive and wait_readable
/// never do. Not thread-safe: one node, one thread.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/can/bus_health.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/id_filter.hpp"

namespace hal::can {

class ScriptedBus final : public CanBus {
 public:
  /// A bus that delivers what `filter` accepts and keeps up to `sent_capacity_frames` sent
  /// frames (a send beyond that is refused with tx_buffer_full and counted in tx_dropped).
  /// Allocates the record of sent frames.
  ScriptedBus(const IdFilter& filter, std::size_t sent_capacity_frames);

  /// Appends `frame` to the script, released once `after_sent_frames` frames were sent and the
  /// clock reached `not_before_ns`. Frames are handed out in the order they were scripted.
  /// Allocates; not for use while the node runs.
  void script(const CanFrame& frame, std::uint64_t after_sent_frames, std::int64_t not_before_ns);

  /// The virtual clock, ns; starts at 0. set_time_ns never moves it back (a later value only).
  void set_time_ns(std::int64_t now_ns) noexcept;
  [[nodiscard]] std::int64_t now_ns() const noexcept { return now_ns_; }

  /// Records `frame` stamped with the clock. invalid_frame for an invalid frame,
  /// tx_buffer_full when the record is full; otherwise ok. O(1); no allocation.
  [[nodiscard]] SendStatus send(const CanFrame& frame) noexcept override;
  /// The next released scripted frame the filter accepts, stamped with the clock. O(1)
  /// amortised; no allocation.
  [[nodiscard]] ReceiveStatus receive(CanFrame& frame) noexcept override;
  /// See the top of this file. Never blocks; a negative timeout waits only for a frame
  /// released by time (the clock moves to it), else reports timeout without moving the clock.
  [[nodiscard]] WaitStatus wait_readable(std::int64_t timeout_ns) noexcept override;
  [[nodiscard]] BusHealth health() const noexcept override { return health_; }

  /// Every frame sent so far, in order, with its send time.
  [[nodiscard]] std::span<const CanFrame> sent_frames() const noexcept { return sent_; }
  /// Scripted frames not handed out yet (including those the filter will pass over).
  [[nodiscard]] std::size_t frames_left() const noexcept { return script_.size() - next_; }

 private:
  struct ScriptedFrame {
    CanFrame frame;
    std::uint64_t after_sent_frames;
    std::int64_t not_before_ns;
  };
  /// Passes over frames the filter refuses; true when script_[next_] is released and accepted.
  bool next_is_released() noexcept;

  IdFilter filter_;
  std::vector<ScriptedFrame> script_;
  std::size_t next_ = 0;
  std::vector<CanFrame> sent_;
  std::int64_t now_ns_ = 0;
  BusHealth health_;
};

}  // namespace hal::can
