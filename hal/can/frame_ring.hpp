#pragma once
/// A first-in first-out queue of frames with a capacity fixed when it
/// is built. The storage is allocated once, in the constructor; push and pop never allocate.
/// Not synchronised: the owner (VirtualBus) holds its lock around every call.
#include <cstddef>
#include <memory>

#include "hal/can/can_frame.hpp"

namespace hal::can {

class FrameRing {
 public:
  /// Room for `capacity_frames` frames (at least 1). Allocates once.
  explicit FrameRing(std::size_t capacity_frames);

  /// Appends a copy of `frame`; false (and the ring unchanged) when full. O(1).
  [[nodiscard]] bool push(const CanFrame& frame) noexcept;
  /// Moves the oldest frame into `frame`; false (and `frame` unchanged) when empty. O(1).
  [[nodiscard]] bool pop(CanFrame& frame) noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] bool full() const noexcept { return size_ == capacity_; }

 private:
  std::size_t capacity_;
  std::unique_ptr<CanFrame[]> slots_;
  std::size_t head_ = 0;  ///< index of the oldest frame
  std::size_t size_ = 0;
};

}  // namespace hal::can
