#pragma once
/// The CanBus over a Linux SocketCAN raw socket (Linux only).
///
/// One PF_CAN/CAN_RAW socket bound to one interface (vcan0 in the HIL tests, can0 on the
/// machine), set up once in open():
///   - CAN_RAW_FILTER: only the identifiers of the IdFilter, and only standard data frames
///     (extended, remote and CAN FD frames never reach us);
///   - CAN_RAW_ERR_FILTER: every error class, accounted in health() (bus-off, error-passive, …);
///   - SO_TIMESTAMPNS: every frame carries the kernel's receive time (CLOCK_REALTIME, ns);
///   - SO_RXQ_OVFL: frames the kernel dropped because our receive queue was full are counted;
///   - CAN_RAW_LOOPBACK (on by default) so other sockets on this host, such as candump or a bus
///     recorder, see what we send; CAN_RAW_RECV_OWN_MSGS off, so we do not read our own frames;
///   - no O_NONBLOCK on the descriptor, so that wait_readable() can block in the receive itself;
///     send(), send_many() and receive() pass MSG_DONTWAIT to every call: they never wait.
/// All allocation happens in open(); send() and send_many() make one system call, receive() one
/// per batch of up to kReceiveBatch frames (none for frames a wait fetched), wait_readable() one
/// (two when its timeout changed: SO_RCVTIMEO), and none allocates. One thread at a time.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hal/can/bus_health.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/can/can_frame.hpp"
#include "hal/can/id_filter.hpp"
#include "hal/can/linux/raw_can_socket.hpp"
#include "hal/can/result.hpp"

namespace hal::can {

struct SocketCanOptions {
  /// CAN_RAW_LOOPBACK: other sockets on this host see the frames this one sends.
  bool loopback = true;
  /// SO_RCVBUF in bytes (the kernel doubles it and enforces a minimum); 0 keeps the default.
  int receive_buffer_bytes = 0;
};

class SocketCanBus final : public CanBus {
 public:
  /// Opens and configures the socket (see the file comment) on `interface_name`. On failure
  /// the message names the interface and the remedy (e.g. "run under tools/vcan-sandbox").
  /// Allocates (error messages, the kernel filter list); the only place that does.
  [[nodiscard]] static Result<SocketCanBus, SocketCanOpenError> open(std::string_view interface_name,
                                                                     const IdFilter& filter,
                                                                     const SocketCanOptions& options = {});

  ~SocketCanBus() override = default;
  SocketCanBus(SocketCanBus&& other) noexcept = default;
  SocketCanBus& operator=(SocketCanBus&& other) noexcept = default;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// One non-blocking send(2). tx_buffer_full on EAGAIN/ENOBUFS (queue full), interface_down
  /// on ENETDOWN, bus_off while the controller last reported bus-off (nothing is written).
  [[nodiscard]] SendStatus send(const CanFrame& frame) noexcept override;
  /// Several frames in one sendmmsg(2); stops at the first frame the kernel refuses.
  [[nodiscard]] std::size_t send_many(std::span<const CanFrame> frames) noexcept override;
  /// Reads until a data frame or an empty queue; error frames read on the way are accounted.
  /// Frames are fetched up to kReceiveBatch at a time with one recvmmsg(2) and handed out one
  /// by one: draining a tick's frames costs one system call, not one per frame (which matters
  /// where system calls are expensive, e.g. under user-mode Linux). A batch shorter than
  /// kReceiveBatch means the queue was empty when it was read: the call after its last frame
  /// reports `empty` without another system call.
  [[nodiscard]] ReceiveStatus receive(CanFrame& frame) noexcept override;
  /// Readable at once while a fetched batch is not handed out yet. Otherwise, for a timeout
  /// above 0: the wait and the receive in one system call, a blocking recvmmsg(2) with
  /// MSG_WAITFORONE that fills the receive batch (ReceiveBatch::fetch_waiting) under the
  /// socket's SO_RCVTIMEO, which is set only when the timeout differs from the last one (a
  /// lockstep node waits with the same timeout every sample: one system call per wait, where
  /// ppoll and recvmmsg made two). `readable` then means frames were fetched (error frames or
  /// filtered frames among them, so receive() may still report `empty`) or the receive met a
  /// pending socket error, which the next receive() reports. The timeout is rounded up to
  /// whole microseconds and by the kernel to its tick (10 ms at CONFIG_HZ=100): a wait never
  /// ends early, but a short one may end up to a tick late. A timeout of 0 (a poll) or below
  /// (no limit) waits with ppoll(2) for POLLIN (POLLERR counts as readable). A signal ends
  /// every wait early with `timeout`.
  [[nodiscard]] WaitStatus wait_readable(std::int64_t timeout_ns) noexcept override;
  /// How many times wait_readable() set SO_RCVTIMEO (a system call each): once for a lockstep
  /// dig whose waits all have the same timeout.
  [[nodiscard]] std::uint64_t receive_timeout_changes() const noexcept { return receive_timeout_.changes(); }
  [[nodiscard]] BusHealth health() const noexcept override { return health_; }

  /// The socket, for a caller that polls several descriptors; still owned by this object.
  [[nodiscard]] int native_handle() const noexcept { return fd_.get(); }
  [[nodiscard]] std::string_view interface_name() const noexcept { return {name_.data(), name_length_}; }

 private:
  SocketCanBus(UniqueFd fd, std::string_view interface_name, const IdFilter& filter) noexcept;

  UniqueFd fd_;
  std::array<char, kMaxInterfaceNameLength> name_{};
  std::size_t name_length_ = 0;
  /// Checked again in user space: the kernel filter list has a size limit (512), above which
  /// open() lets every standard frame through.
  IdFilter filter_;
  BusHealth health_;
  /// Last SO_RXQ_OVFL value: the kernel counts drops since the socket was opened, mod 2^32.
  std::uint32_t kernel_drop_count_ = 0;

 public:
  static constexpr std::size_t kReceiveBatch = 32;

 private:
  /// struct can_frame is 16 bytes.
  ReceiveBatch<kReceiveBatch, 16> batch_;
  // Where the kernel gives no receive timestamps (qemu-user does not pass SO_TIMESTAMPNS on),
  // the frames of one fetch share one clock reading, taken at the first of them: one clock
  // read per batch, not per frame (a clock read is a system call there). -1: not read yet.
  std::int64_t fetch_read_ns_ = -1;
  /// SO_RCVTIMEO as last set by wait_readable().
  ReceiveTimeout receive_timeout_;
  /// errno of a waiting fetch that failed, for the next receive() to report; 0: none.
  int pending_receive_error_ = 0;
};

}  // namespace hal::can
