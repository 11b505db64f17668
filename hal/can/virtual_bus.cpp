#include "hal/can/virtual_bus.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace hal::can {

VirtualBus::~VirtualBus() {
  if (!endpoints_.empty()) {
    std::fputs("hal::can::VirtualBus destroyed while endpoints are attached to it\n", stderr);
    std::abort();
  }
}

void VirtualBus::set_time_ns(std::int64_t now_ns) noexcept {
  const std::lock_guard lock(mutex_);
  now_ns_ = now_ns;
}

void VirtualBus::advance_time_ns(std::int64_t delta_ns) noexcept {
  const std::lock_guard lock(mutex_);
  now_ns_ += delta_ns;
}

std::int64_t VirtualBus::now_ns() const noexcept {
  const std::lock_guard lock(mutex_);
  return now_ns_;
}

std::size_t VirtualBus::endpoint_count() const noexcept {
  const std::lock_guard lock(mutex_);
  return endpoints_.size();
}

std::uint64_t VirtualBus::frames_on_wire() const noexcept {
  const std::lock_guard lock(mutex_);
  return frames_on_wire_;
}

void VirtualBus::attach(VirtualBusEndpoint& endpoint) {
  const std::lock_guard lock(mutex_);
  endpoints_.push_back(&endpoint);
}

void VirtualBus::detach(VirtualBusEndpoint& endpoint) noexcept {
  const std::lock_guard lock(mutex_);
  std::erase(endpoints_, &endpoint);
}

void VirtualBus::deliver_locked(const VirtualBusEndpoint& sender, const CanFrame& frame) noexcept {
  ++frames_on_wire_;
  CanFrame stamped = frame;
  stamped.timestamp_ns = now_ns_;
  // What a receiver gets beyond the payload is defined (zero), whatever the sender left there.
  std::fill(stamped.data.begin() + stamped.dlc, stamped.data.end(), std::uint8_t{0});
  bool delivered = false;
  for (VirtualBusEndpoint* receiver : endpoints_) {
    if (receiver == &sender || !receiver->filter_.accepts(frame.id)) continue;
    if (receiver->queue_.push(stamped)) {
      delivered = true;
    } else {
      ++receiver->health_.rx_overflows;
    }
  }
  if (delivered) frame_delivered_.notify_all();
}

VirtualBusEndpoint::VirtualBusEndpoint(VirtualBus& bus, const IdFilter& filter, std::size_t receive_capacity_frames)
    : bus_(bus), filter_(filter), queue_(receive_capacity_frames) {
  bus_.attach(*this);
}

VirtualBusEndpoint::~VirtualBusEndpoint() { bus_.detach(*this); }

SendStatus VirtualBusEndpoint::send(const CanFrame& frame) noexcept {
  const std::lock_guard lock(bus_.mutex_);
  if (!frame.is_valid()) {
    ++health_.tx_dropped;
    return SendStatus::invalid_frame;
  }
  if (health_.bus_off) {
    ++health_.tx_dropped;
    return SendStatus::bus_off;
  }
  bus_.deliver_locked(*this, frame);
  ++health_.frames_sent;
  return SendStatus::ok;
}

ReceiveStatus VirtualBusEndpoint::receive(CanFrame& frame) noexcept {
  const std::lock_guard lock(bus_.mutex_);
  if (!queue_.pop(frame)) return ReceiveStatus::empty;
  record_data_frame_received(health_);
  return ReceiveStatus::frame;
}

WaitStatus VirtualBusEndpoint::wait_readable(std::int64_t timeout_ns) noexcept {
  std::unique_lock lock(bus_.mutex_);
  const auto readable = [this] { return !queue_.empty(); };
  // A poll needs no clock: wait_for(0) would still go through a timed futex wait.
  if (timeout_ns == 0) return readable() ? WaitStatus::readable : WaitStatus::timeout;
  if (timeout_ns < 0) {
    bus_.frame_delivered_.wait(lock, readable);
    return WaitStatus::readable;
  }
  return bus_.frame_delivered_.wait_for(lock, std::chrono::nanoseconds(timeout_ns), readable) ? WaitStatus::readable
                                                                                              : WaitStatus::timeout;
}

BusHealth VirtualBusEndpoint::health() const noexcept {
  const std::lock_guard lock(bus_.mutex_);
  return health_;
}

void VirtualBusEndpoint::inject_error_frame(const CanErrorFrame& frame) noexcept {
  const std::lock_guard lock(bus_.mutex_);
  record_error_frame(frame, health_);
}

std::size_t VirtualBusEndpoint::queued_frames() const noexcept {
  const std::lock_guard lock(bus_.mutex_);
  return queue_.size();
}

}  // namespace hal::can
