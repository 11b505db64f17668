#pragma once
/// Every frame on a SocketCAN interface, as a bus recorder needs it (Linux only).
///
/// Where SocketCanBus (socket_can_bus.hpp) moves the classical 11-bit data frames of our
/// protocol and keeps everything else out, a capture lets everything in: standard and
/// extended identifiers, data and remote frames, every error class, and CAN FD frames where
/// the kernel can deliver them (CAN_RAW_FD_FRAMES). Each frame comes out as a LoggedFrame
/// (logged_frame.hpp) with the kernel's receive time, ready for the candump log writer.
/// Frames are fetched kBatch at a time with one recvmmsg(2); frames the kernel dropped
/// because the receive queue was full are counted (SO_RXQ_OVFL), never hidden.
/// All allocation happens in open(). One thread at a time.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/can/can_bus.hpp"
#include "hal/can/linux/raw_can_socket.hpp"
#include "hal/can/logged_frame.hpp"
#include "hal/can/result.hpp"

namespace hal::can {

struct SocketCanCaptureOptions {
  /// SO_RCVBUF in bytes: room for the traffic between two drains (0: the kernel's default).
  int receive_buffer_bytes = 0;
};

enum class CaptureStatus : std::uint8_t {
  frame,  ///< a frame was returned
  empty,  ///< nothing queued
  error,  ///< the receive call failed (last_os_error() says why); the capture stays usable
};

class SocketCanCapture {
 public:
  /// Opens a capture on `interface_name` (failures as SocketCanBus::open: the message names
  /// the interface and the remedy). Allocates; the only call that does.
  [[nodiscard]] static Result<SocketCanCapture, SocketCanOpenError> open(std::string_view interface_name,
                                                                         const SocketCanCaptureOptions& options = {});

  ~SocketCanCapture() = default;
  SocketCanCapture(SocketCanCapture&& other) noexcept = default;
  SocketCanCapture& operator=(SocketCanCapture&& other) noexcept = default;
  SocketCanCapture(const SocketCanCapture&) = delete;
  SocketCanCapture& operator=(const SocketCanCapture&) = delete;

  /// The next frame, of any kind, or `empty`. A batch shorter than kBatch means the queue was
  /// empty when it was read: the call after its last frame reports `empty` without another
  /// system call. A message of a size that is neither a CAN nor a CAN FD frame (never seen)
  /// is counted in unreadable_messages() and skipped. No allocation.
  [[nodiscard]] CaptureStatus receive(LoggedFrame& frame) noexcept;
  /// ppoll(2) for POLLIN, at most `timeout_ns` (negative: no limit); readable at once while a
  /// fetched batch is not handed out yet.
  [[nodiscard]] WaitStatus wait_readable(std::int64_t timeout_ns) noexcept;

  /// Frames returned by receive() so far.
  [[nodiscard]] std::uint64_t frames_received() const noexcept { return frames_received_; }
  /// Frames the kernel dropped from the full receive queue (the log misses them).
  [[nodiscard]] std::uint64_t kernel_drops() const noexcept { return kernel_drops_; }
  [[nodiscard]] std::uint64_t unreadable_messages() const noexcept { return unreadable_messages_; }
  [[nodiscard]] int last_os_error() const noexcept { return last_os_error_; }
  /// False where the kernel refused CAN FD frames: FD traffic then cannot be seen at all.
  [[nodiscard]] bool fd_frames_enabled() const noexcept { return fd_frames_enabled_; }

  static constexpr std::size_t kBatch = 64;

 private:
  /// struct canfd_frame (72 bytes) or struct can_frame (16).
  using Batch = ReceiveBatch<kBatch, 72>;

  SocketCanCapture(UniqueFd fd, const InterfaceName& name, bool fd_frames_enabled) noexcept;
  void convert(Batch::Message& message, LoggedFrame& frame) noexcept;

  UniqueFd fd_;
  InterfaceName name_;
  bool fd_frames_enabled_ = false;
  std::uint64_t frames_received_ = 0;
  std::uint64_t kernel_drops_ = 0;
  std::uint32_t kernel_drop_count_ = 0;  // last SO_RXQ_OVFL value, mod 2^32
  std::uint64_t unreadable_messages_ = 0;
  int last_os_error_ = 0;
  Batch batch_;
};

}  // namespace hal::can
