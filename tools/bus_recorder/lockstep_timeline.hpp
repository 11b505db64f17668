#pragma once
/// Stamps a lockstep dig's frames with the machine's time instead of the wall clock's.
///
/// In lockstep (docs/RUNTIME.md) the plant advances one subinterval per SYNC frame, as fast as
/// the processes run, so the kernel's receive times say how fast the host was, not when the
/// machine did what. The timeline gives each frame the subinterval it belongs to and the time
/// t0 + k·subinterval of that subinterval k:
///   - SYNC(k) belongs to subinterval k (its Tick signal);
///   - a sensor frame (EncoderBoomArm, EncoderBucket, BucketForce) to the subinterval its
///     alive counter names: the plant stamps the three frames of subinterval k with k mod 16
///     (docs/PROTOCOL.md), counted on from the previous sensor frame's subinterval;
///   - every other frame (commands, status frames, foreign or damaged frames, error frames) to
///     the subinterval of the latest sensor frame (before any, of the latest SYNC): it was
///     sent in answer to what the machine had just measured.
/// Within a subinterval the frames keep their order of arrival, each 1 µs after the one
/// before (the log's resolution); SYNC(k) therefore comes first, then the sensor set of k,
/// then what answered it. A controller sends a sample period's SYNCs ahead of their sensor
/// sets, so frames are reordered: held back until no later frame can still belong before them.
/// t0 is the kernel time of the first SYNC minus its tick's time, so the log stays on the
/// wall clock's epoch. Frames before the first SYNC keep their kernel time, and so do, shifted
/// to continue the machine time, frames after SYNCs have stopped for `idle_after_ns` (a
/// finished dig's last heartbeats). Only frames with a valid E2E CRC move the timeline.
///
/// Test code and tools; allocates as it buffers.
#include <climits>
#include <cstdint>
#include <deque>
#include <vector>

#include "hal/can/logged_frame.hpp"

namespace excavator::tools {

class LockstepTimeline {
 public:
  /// `subinterval_ns` > 0 (the configuration's timing.subinterval_s); `idle_after_ns` ≥ 0.
  LockstepTimeline(std::int64_t subinterval_ns, std::int64_t idle_after_ns);

  /// Takes the next frame in order of arrival (its timestamp the kernel's receive time).
  void add(const hal::can::LoggedFrame& frame);
  /// Moves the frames whose place and time are final to `out`, in log order; with `all`,
  /// every frame held (at the end of the recording). Returns how many were moved.
  std::size_t take_ready(std::vector<hal::can::LoggedFrame>& out, bool all);

  /// Frames held back (for tests and the recorder's memory bound).
  [[nodiscard]] std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    hal::can::LoggedFrame frame;
    std::int64_t subinterval;     ///< where it sorts; kBeforeStart / kAfterStop for fixed stamps
    std::int64_t fixed_stamp_ns;  ///< its stamp when not placed on the machine's time, else -1
  };
  enum class Role : std::uint8_t { sync, sensor, other };
  static Role role_of(const hal::can::LoggedFrame& frame, std::uint32_t& sync_tick);
  void hold(const hal::can::LoggedFrame& frame, std::int64_t subinterval, std::int64_t fixed_stamp_ns);
  /// Stamps and moves to ready_ every held frame that sorts before `limit`.
  void release_before(std::int64_t limit);
  void start_at(const hal::can::LoggedFrame& sync, std::uint32_t tick);
  [[nodiscard]] std::int64_t current_subinterval() const;

  static constexpr std::int64_t kBeforeStart = INT64_MIN;
  static constexpr std::int64_t kAfterStop = INT64_MAX;

  std::int64_t subinterval_ns_;
  std::int64_t idle_after_ns_;
  bool started_ = false;                  // a SYNC has been seen
  std::int64_t t0_ns_ = 0;                // time of subinterval 0
  std::int64_t sensor_subinterval_ = -1;  // of the latest sensor frame, -1 before the first
  std::int64_t sync_subinterval_ = 0;     // of the latest SYNC
  std::int64_t last_sync_kernel_ns_ = 0;
  bool idle_ = false;                       // SYNCs stopped: frames keep their kernel-time spacing
  std::int64_t idle_offset_ns_ = 0;         // stamp − kernel time while idle
  std::int64_t last_stamp_ns_ = INT64_MIN;  // of the last frame released
  std::deque<Held> held_;                   // sorted by subinterval, stable
  std::vector<hal::can::LoggedFrame> ready_;
};

}  // namespace excavator::tools
