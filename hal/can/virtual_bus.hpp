#pragma once
/// An in-process CAN bus for unit tests and the in-process lockstep.
///
/// A VirtualBus is the wire; each VirtualBusEndpoint attached to it is one node with its own
/// CanBus interface, acceptance filter and receive queue. A frame sent by one endpoint is
/// delivered, in the same call, to every other endpoint whose filter accepts it (never back to
/// the sender, like SocketCAN without CAN_RAW_RECV_OWN_MSGS), stamped with the bus's virtual
/// clock, so a run is deterministic: the same sends at the same virtual times give the same
/// frames with the same timestamps. A receiver whose queue is full loses the frame and counts it
/// (rx_overflows); the sender still sees `ok`, as on a real bus, where a full receiver does not
/// stop the transmission.
///
/// Thread safety: all endpoints of one bus share the bus's lock, so endpoints may be used from
/// different threads (a plant thread and a controller thread), and wait_readable() really waits.
/// Memory: each endpoint allocates its queue once, when it is built; send, receive and
/// wait_readable never allocate.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "hal/can/bus_health.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/can/error_frame.hpp"
#include "hal/can/frame_ring.hpp"
#include "hal/can/id_filter.hpp"

namespace hal::can {

class VirtualBusEndpoint;

class VirtualBus {
 public:
  VirtualBus() = default;
  /// Every endpoint must be gone before its bus (a programming error otherwise: aborts).
  ~VirtualBus();
  VirtualBus(const VirtualBus&) = delete;
  VirtualBus& operator=(const VirtualBus&) = delete;
  VirtualBus(VirtualBus&&) = delete;
  VirtualBus& operator=(VirtualBus&&) = delete;

  /// The virtual clock that stamps every frame sent from now on, in ns. Starts at 0. The
  /// clock is the test's or the lockstep runner's to move; it may be set to any value.
  void set_time_ns(std::int64_t now_ns) noexcept;
  void advance_time_ns(std::int64_t delta_ns) noexcept;
  [[nodiscard]] std::int64_t now_ns() const noexcept;

  [[nodiscard]] std::size_t endpoint_count() const noexcept;
  /// Frames put on the wire so far (sent by any endpoint, whoever received them).
  [[nodiscard]] std::uint64_t frames_on_wire() const noexcept;

 private:
  friend class VirtualBusEndpoint;
  void attach(VirtualBusEndpoint& endpoint);
  void detach(VirtualBusEndpoint& endpoint) noexcept;
  /// Delivers `frame` to every endpoint but `sender`; the caller holds mutex_.
  void deliver_locked(const VirtualBusEndpoint& sender, const CanFrame& frame) noexcept;

  mutable std::mutex mutex_;
  std::condition_variable frame_delivered_;
  std::vector<VirtualBusEndpoint*> endpoints_;
  std::int64_t now_ns_ = 0;
  std::uint64_t frames_on_wire_ = 0;
};

class VirtualBusEndpoint final : public CanBus {
 public:
  /// Attaches a node to `bus` that receives the identifiers `filter` accepts into a queue of
  /// `receive_capacity_frames` (at least 1). Allocates the queue (and may grow the bus's list
  /// of endpoints); `bus` must outlive the endpoint.
  VirtualBusEndpoint(VirtualBus& bus, const IdFilter& filter, std::size_t receive_capacity_frames);
  /// Detaches from the bus; frames still queued are discarded.
  ~VirtualBusEndpoint() override;
  VirtualBusEndpoint(const VirtualBusEndpoint&) = delete;
  VirtualBusEndpoint& operator=(const VirtualBusEndpoint&) = delete;
  VirtualBusEndpoint(VirtualBusEndpoint&&) = delete;
  VirtualBusEndpoint& operator=(VirtualBusEndpoint&&) = delete;

  /// Delivers to the other endpoints (O(endpoints)). invalid_frame for an invalid frame,
  /// bus_off while an injected bus-off is in force; otherwise ok.
  [[nodiscard]] SendStatus send(const CanFrame& frame) noexcept override;
  /// O(1).
  [[nodiscard]] ReceiveStatus receive(CanFrame& frame) noexcept override;
  /// Waits on the bus's condition variable (real time, steady clock).
  [[nodiscard]] WaitStatus wait_readable(std::int64_t timeout_ns) noexcept override;
  [[nodiscard]] BusHealth health() const noexcept override;

  /// Test hook: this node's controller reports `frame` (bus-off, error-passive, …), as a
  /// SocketCAN controller would with an error frame; accounted exactly like SocketCanBus does.
  void inject_error_frame(const CanErrorFrame& frame) noexcept;

  /// Frames waiting in this endpoint's queue.
  [[nodiscard]] std::size_t queued_frames() const noexcept;
  [[nodiscard]] std::size_t receive_capacity_frames() const noexcept { return queue_.capacity(); }

 private:
  friend class VirtualBus;

  VirtualBus& bus_;
  IdFilter filter_;
  FrameRing queue_;   // guarded by bus_.mutex_
  BusHealth health_;  // guarded by bus_.mutex_
};

}  // namespace hal::can
