#pragma once
/// Opening a SocketCAN raw socket on one interface, shared by the bus (socket_can_bus.hpp) and
/// the capture a recorder uses (socket_can_capture.hpp): the checks that give a user a remedy
/// instead of an errno (no CAN in the kernel, no such interface, not CAN, down), the socket
/// options both need, and the reading of a received message's ancillary data (receive time,
/// the kernel's drop counter). Linux only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "hal/can/can_bus.hpp"
#include "hal/can/result.hpp"

struct can_filter;
struct msghdr;

namespace hal::can {

struct SocketCanOpenError {
  enum class Code : std::uint8_t {
    invalid_interface_name,  ///< empty or longer than 15 characters
    no_can_support,          ///< EAFNOSUPPORT: the kernel has no CAN at all
    no_raw_can_support,      ///< EPROTONOSUPPORT: CAN without the can-raw protocol
    no_such_interface,       ///< no network interface of that name
    not_a_can_interface,     ///< the interface exists but is not CAN (e.g. "lo")
    interface_down,          ///< the interface exists but is not up
    system_error,            ///< any other failing call; `os_error` and `message` say which
  };
  Code code = Code::system_error;
  /// errno of the failing call, 0 when no call failed (a bad name).
  int os_error = 0;
  /// One line for the user: what failed, on which interface, and what to do about it.
  std::string message;
};

/// Lower-case name of the code ("no_such_interface", …), for logs and test messages.
[[nodiscard]] std::string_view to_string(SocketCanOpenError::Code code) noexcept;

/// What a raw socket is set up with before bind(), so that no unwanted frame is queued.
struct RawSocketSetup {
  /// CAN_RAW_FILTER entries; empty: no frame at all (error frames aside).
  std::span<const can_filter> filters;
  /// CAN_RAW_LOOPBACK: other sockets on this host see the frames this one sends.
  bool loopback = true;
  /// CAN_RAW_FD_FRAMES: CAN FD frames are delivered too (tried; where the kernel refuses,
  /// `fd_frames_enabled` says so and classical frames still arrive).
  bool fd_frames = false;
  /// SO_RCVBUF in bytes (SO_RCVBUFFORCE first, which CAP_NET_ADMIN may exceed
  /// net.core.rmem_max with); 0 keeps the default.
  int receive_buffer_bytes = 0;
  /// Without O_NONBLOCK, so that a receive can block (ReceiveBatch::fetch_waiting). The owner
  /// then passes MSG_DONTWAIT to every call that must not wait (send, sendmmsg and the
  /// non-blocking fetch here all do).
  bool blocking = false;
};

/// A socket descriptor that is closed with its owner and moves with it.
class UniqueFd {
 public:
  UniqueFd() noexcept = default;
  explicit UniqueFd(int fd) noexcept : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  [[nodiscard]] int get() const noexcept { return fd_; }

 private:
  void reset() noexcept;
  int fd_ = -1;
};

struct RawSocket {
  UniqueFd fd;
  bool fd_frames_enabled = false;
};

/// A close-on-exec PF_CAN/CAN_RAW socket (non-blocking unless `setup.blocking`) bound to `interface_name`, with
/// `setup`, every error class (CAN_RAW_ERR_FILTER), SO_TIMESTAMPNS and SO_RXQ_OVFL, and
/// without our own frames (CAN_RAW_RECV_OWN_MSGS off). The result owns the descriptor. On
/// failure nothing stays open and the message names the interface and the remedy.
/// Allocates (messages).
[[nodiscard]] Result<RawSocket, SocketCanOpenError> open_raw_can_socket(std::string_view interface_name,
                                                                        const RawSocketSetup& setup);

/// What the kernel attached to one received message.
struct ReceiveMetadata {
  bool has_timestamp = false;
  std::int64_t timestamp_ns = 0;  ///< SO_TIMESTAMPNS: CLOCK_REALTIME at reception
  bool has_drop_count = false;
  std::uint32_t drop_count = 0;  ///< SO_RXQ_OVFL: frames this socket lost so far, mod 2^32
};

/// The ancillary data of `header` (after recvmsg/recvmmsg). O(control length); no allocation.
[[nodiscard]] ReceiveMetadata receive_metadata(msghdr& header) noexcept;

/// ppoll(2) for POLLIN on `fd`, at most `timeout_ns` (negative: no limit). POLLERR counts as
/// readable (the next receive reports the pending error); a signal ends the wait early with
/// `timeout`; a failing call gives `error` and leaves its errno in `os_error`.
[[nodiscard]] WaitStatus wait_until_readable(int fd, std::int64_t timeout_ns, int& os_error) noexcept;

/// CLOCK_REALTIME now, ns: the kernel's receive clock, for a frame that came without a stamp.
[[nodiscard]] std::int64_t realtime_now_ns() noexcept;

/// How one receive call ended.
enum class FetchStatus : std::uint8_t {
  fetched,      ///< one message or more
  empty,        ///< nothing queued (non-blocking), or nothing arrived before SO_RCVTIMEO (waiting)
  interrupted,  ///< a signal ended a waiting receive before anything arrived (EINTR)
  failed,       ///< the call failed; its errno is in `os_error` (a pending socket error, e.g. ENETDOWN)
};

/// The SO_RCVTIMEO of one socket, set only when it changes: a lockstep node waits with the
/// same timeout sample after sample, so the option costs one system call at its first wait
/// and after a change, not one per wait. No allocation.
class ReceiveTimeout {
 public:
  /// Makes the receive timeout of `fd` `timeout_ns` (> 0) rounded up to whole microseconds
  /// (the kernel rounds it up again, to its scheduler tick: 10 ms at CONFIG_HZ=100), capped at
  /// a day. No system call when it is already that. False when setsockopt failed (errno in
  /// `os_error`).
  bool set(int fd, std::int64_t timeout_ns, int& os_error) noexcept;
  /// The timeout in force, microseconds; 0 before the first set() (the kernel's: none).
  [[nodiscard]] std::int64_t current_us() const noexcept { return current_us_; }
  /// How many set() calls changed the option, each one setsockopt(2).
  [[nodiscard]] std::uint64_t changes() const noexcept { return changes_; }

 private:
  std::int64_t current_us_ = 0;
  std::uint64_t changes_ = 0;
};

/// Room for a received message's ancillary data (timestamp, drop counter).
inline constexpr std::size_t kAncillaryBytes = 64;

/// One message a receive batch holds: the frame's bytes and its ancillary data.
template <std::size_t FrameBytes>
struct BatchedMessage {
  alignas(8) std::array<unsigned char, FrameBytes> bytes{};
  alignas(8) std::array<unsigned char, kAncillaryBytes> control{};
  std::size_t length = 0;
  std::size_t control_length = 0;
};

/// Up to Capacity messages fetched with one recvmmsg(2) and handed out one by one. A fetch
/// that returned fewer than Capacity means the queue was empty behind them: the caller can
/// report "empty" after the last without asking the kernel again. No allocation.
template <std::size_t Capacity, std::size_t FrameBytes>
class ReceiveBatch {
 public:
  using Message = BatchedMessage<FrameBytes>;

  /// The next fetched message, or nullptr when all are handed out.
  [[nodiscard]] Message* next() noexcept { return next_ < count_ ? &messages_[next_++] : nullptr; }
  [[nodiscard]] bool has_more() const noexcept { return next_ < count_; }
  /// True once, after the last message of a short fetch: the queue is known to be empty.
  [[nodiscard]] bool take_known_empty() noexcept {
    if (!was_short_) return false;
    was_short_ = false;
    count_ = next_ = 0;
    return true;
  }
  /// One non-blocking recvmmsg(2) on `fd` (EINTR retried). False when nothing was fetched:
  /// the queue was empty (os_error untouched) or the call failed (os_error = errno).
  bool fetch(int fd, int& os_error) noexcept { return fill(fd, false, os_error) == FetchStatus::fetched; }
  /// One blocking recvmmsg(2) with MSG_WAITFORONE on `fd`, which must be a blocking socket
  /// (RawSocketSetup::blocking) with its SO_RCVTIMEO set (ReceiveTimeout): it waits until the
  /// first message arrives or the timeout passes, then takes, without waiting, whatever is
  /// queued behind the first, up to Capacity. recvmmsg's own timeout argument is not used: the
  /// kernel checks it only after a message arrived (recvmmsg(2), BUGS). A signal ends the
  /// wait (`interrupted`; the socket has a timeout, so the call is not restarted even under
  /// SA_RESTART, signal(7)). No allocation.
  FetchStatus fetch_waiting(int fd, int& os_error) noexcept { return fill(fd, true, os_error); }

 private:
  FetchStatus fill(int fd, bool wait_for_first, int& os_error) noexcept;

  std::array<Message, Capacity> messages_{};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  bool was_short_ = false;
};

/// recvmmsg(2) of up to 64 messages into `frames` (each `frame_bytes` long) and `controls`
/// (each kAncillaryBytes long), their lengths into `lengths` and `control_lengths`, the count
/// into `count`. `wait_for_first`: blocking with MSG_WAITFORONE (see fetch_waiting), else
/// MSG_DONTWAIT with EINTR retried. The template above calls it; no allocation.
FetchStatus receive_messages(int fd, std::span<unsigned char* const> frames, std::size_t frame_bytes,
                             std::span<unsigned char* const> controls, std::span<std::size_t> lengths,
                             std::span<std::size_t> control_lengths, bool wait_for_first, std::size_t& count,
                             int& os_error) noexcept;

template <std::size_t Capacity, std::size_t FrameBytes>
FetchStatus ReceiveBatch<Capacity, FrameBytes>::fill(int fd, bool wait_for_first, int& os_error) noexcept {
  std::array<unsigned char*, Capacity> frames{};
  std::array<unsigned char*, Capacity> controls{};
  std::array<std::size_t, Capacity> lengths{};
  std::array<std::size_t, Capacity> control_lengths{};
  for (std::size_t i = 0; i < Capacity; ++i) {
    frames[i] = messages_[i].bytes.data();
    controls[i] = messages_[i].control.data();
  }
  std::size_t received = 0;
  const FetchStatus status =
      receive_messages(fd, frames, FrameBytes, controls, lengths, control_lengths, wait_for_first, received, os_error);
  count_ = next_ = 0;
  was_short_ = false;
  if (status != FetchStatus::fetched) return status;
  count_ = received;
  for (std::size_t i = 0; i < count_; ++i) {
    messages_[i].length = lengths[i];
    messages_[i].control_length = control_lengths[i];
  }
  was_short_ = count_ < Capacity;
  return status;
}

}  // namespace hal::can
