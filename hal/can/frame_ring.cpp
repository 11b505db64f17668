#include "hal/can/frame_ring.hpp"

#include <algorithm>

namespace hal::can {

FrameRing::FrameRing(std::size_t capacity_frames)
    : capacity_(std::max<std::size_t>(capacity_frames, 1)), slots_(std::make_unique<CanFrame[]>(capacity_)) {}

bool FrameRing::push(const CanFrame& frame) noexcept {
  if (full()) return false;
  std::size_t tail = head_ + size_;
  if (tail >= capacity_) tail -= capacity_;
  slots_[tail] = frame;
  ++size_;
  return true;
}

bool FrameRing::pop(CanFrame& frame) noexcept {
  if (empty()) return false;
  frame = slots_[head_];
  ++head_;
  if (head_ == capacity_) head_ = 0;
  --size_;
  return true;
}

}  // namespace hal::can
