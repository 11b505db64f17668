#include "hal/can/linux/socket_can_capture.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/socket.h>
#include <unistd.h>
#include <utility>

namespace hal::can {

static_assert(sizeof(canfd_frame) == 72, "the receive batch holds one struct canfd_frame");
static_assert(CAN_MAX_RAW_DLC == kMaxRawDlc);
static_assert(CANFD_MAX_DLEN == kMaxFdDataLength);
static_assert(CAN_EFF_MASK == kMaxExtendedId);

Result<SocketCanCapture, SocketCanOpenError> SocketCanCapture::open(std::string_view interface_name,
                                                                    const SocketCanCaptureOptions& options) {
  // One filter that matches every identifier: can_id 0 under mask 0 (standard, extended,
  // remote); error frames come through CAN_RAW_ERR_FILTER.
  const can_filter everything{0, 0};
  RawSocketSetup setup;
  setup.filters = std::span<const can_filter>(&everything, 1);
  setup.loopback = true;
  setup.fd_frames = true;
  setup.receive_buffer_bytes = options.receive_buffer_bytes;
  auto socket = open_raw_can_socket(interface_name, setup);
  if (!socket) return Failure{std::move(socket).error()};
  // open_raw_can_socket accepted the name, so it is a valid InterfaceName.
  const auto name = InterfaceName::from(interface_name).value_or(InterfaceName{});
  return SocketCanCapture(std::move(socket->fd), name, socket->fd_frames_enabled);
}

SocketCanCapture::SocketCanCapture(UniqueFd fd, const InterfaceName& name, bool fd_frames_enabled) noexcept
    : fd_(std::move(fd)), name_(name), fd_frames_enabled_(fd_frames_enabled) {}

void SocketCanCapture::convert(Batch::Message& message, LoggedFrame& frame) noexcept {
  frame = LoggedFrame{};
  frame.interface_name = name_;
  msghdr header{};
  header.msg_control = message.control.data();
  header.msg_controllen = message.control_length;
  const ReceiveMetadata metadata = receive_metadata(header);
  if (metadata.has_drop_count) {
    // Unsigned difference: correct across the kernel counter's wrap-around.
    kernel_drops_ += static_cast<std::uint32_t>(metadata.drop_count - kernel_drop_count_);
    kernel_drop_count_ = metadata.drop_count;
  }
  frame.timestamp_ns = metadata.has_timestamp ? metadata.timestamp_ns : realtime_now_ns();

  if (message.length == CANFD_MTU) {
    canfd_frame raw{};
    std::memcpy(&raw, message.bytes.data(), sizeof raw);
    frame.type = LoggedFrameType::fd;
    frame.extended = (raw.can_id & CAN_EFF_FLAG) != 0U;
    frame.id = raw.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.length = std::min<std::uint8_t>(raw.len, kMaxFdDataLength);
    frame.fd_flags = static_cast<std::uint8_t>(raw.flags & 0x0FU);
    std::copy_n(raw.data, frame.length, frame.data.begin());
    return;
  }
  can_frame raw{};
  std::memcpy(&raw, message.bytes.data(), sizeof raw);
  frame.length = std::min<std::uint8_t>(raw.len, kMaxDataLength);
  if ((raw.can_id & CAN_ERR_FLAG) != 0U) {
    frame.type = LoggedFrameType::error;
    frame.id = raw.can_id & CAN_ERR_MASK;
  } else {
    frame.extended = (raw.can_id & CAN_EFF_FLAG) != 0U;
    frame.id = raw.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.type = (raw.can_id & CAN_RTR_FLAG) != 0U ? LoggedFrameType::remote : LoggedFrameType::data;
    // A classical 8-byte frame sent with a raw DLC of 9..15 (CAN_CTRLMODE_CC_LEN8_DLC).
    if (frame.type == LoggedFrameType::data && frame.length == kMaxDataLength && raw.len8_dlc > kMaxDataLength &&
        raw.len8_dlc <= CAN_MAX_RAW_DLC) {
      frame.len8_dlc = raw.len8_dlc;
    }
  }
  if (frame.type != LoggedFrameType::remote) std::copy_n(raw.data, frame.length, frame.data.begin());
}

CaptureStatus SocketCanCapture::receive(LoggedFrame& frame) noexcept {
  for (;;) {
    Batch::Message* message = batch_.next();
    if (message == nullptr) {
      if (batch_.take_known_empty()) return CaptureStatus::empty;
      int os_error = 0;
      if (!batch_.fetch(fd_.get(), os_error)) {
        if (os_error == 0) return CaptureStatus::empty;
        last_os_error_ = os_error;
        return CaptureStatus::error;
      }
      continue;
    }
    if (message->length != CAN_MTU && message->length != CANFD_MTU) {
      ++unreadable_messages_;
      continue;
    }
    convert(*message, frame);
    ++frames_received_;
    return CaptureStatus::frame;
  }
}

WaitStatus SocketCanCapture::wait_readable(std::int64_t timeout_ns) noexcept {
  if (batch_.has_more()) return WaitStatus::readable;
  return wait_until_readable(fd_.get(), timeout_ns, last_os_error_);
}

}  // namespace hal::can
