#include "hal/can/linux/socket_can_bus.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace hal::can {

// error_frame.hpp repeats the kernel's values so that error accounting is portable; prove it.
static_assert(error_class::kTxTimeout == CAN_ERR_TX_TIMEOUT);
static_assert(error_class::kLostArbitration == CAN_ERR_LOSTARB);
static_assert(error_class::kController == CAN_ERR_CRTL);
static_assert(error_class::kProtocol == CAN_ERR_PROT);
static_assert(error_class::kTransceiver == CAN_ERR_TRX);
static_assert(error_class::kNoAck == CAN_ERR_ACK);
static_assert(error_class::kBusOff == CAN_ERR_BUSOFF);
static_assert(error_class::kBusError == CAN_ERR_BUSERROR);
static_assert(error_class::kRestarted == CAN_ERR_RESTARTED);
static_assert(error_class::kErrorCounters == CAN_ERR_CNT);
static_assert(error_class::kAll == CAN_ERR_MASK);
static_assert(controller_status::kRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW);
static_assert(controller_status::kTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW);
static_assert(controller_status::kRxWarning == CAN_ERR_CRTL_RX_WARNING);
static_assert(controller_status::kTxWarning == CAN_ERR_CRTL_TX_WARNING);
static_assert(controller_status::kRxPassive == CAN_ERR_CRTL_RX_PASSIVE);
static_assert(controller_status::kTxPassive == CAN_ERR_CRTL_TX_PASSIVE);
static_assert(controller_status::kBackToActive == CAN_ERR_CRTL_ACTIVE);
static_assert(kMaxDataLength == CAN_MAX_DLEN);

namespace {

/// A kernel filter entry that passes exactly one standard data frame identifier: the mask
/// covers the EFF and RTR flags too, so extended and remote frames with the same low bits fail.
constexpr canid_t kStandardDataFrameMask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;

/// The kernel filter list for `filter`: one entry per accepted identifier, or a single entry
/// passing every standard data frame when all are accepted or the list would be too long.
std::vector<can_filter> kernel_filters(const IdFilter& filter) {
  std::vector<can_filter> filters;
  if (filter.accepts_all() || filter.accepted_count() > CAN_RAW_FILTER_MAX) {
    filters.push_back(can_filter{0, CAN_EFF_FLAG | CAN_RTR_FLAG});
    return filters;
  }
  filters.reserve(filter.accepted_count());
  for (std::uint16_t id = 0; id <= kMaxStandardId; ++id) {
    if (filter.accepts(id)) filters.push_back(can_filter{id, kStandardDataFrameMask});
  }
  return filters;
}

}  // namespace

Result<SocketCanBus, SocketCanOpenError> SocketCanBus::open(std::string_view interface_name, const IdFilter& filter,
                                                            const SocketCanOptions& options) {
  const std::vector<can_filter> filters = kernel_filters(filter);
  RawSocketSetup setup;
  setup.filters = filters;
  setup.loopback = options.loopback;
  setup.receive_buffer_bytes = options.receive_buffer_bytes;
  setup.blocking = true;  // for wait_readable's blocking fetch; every other call passes MSG_DONTWAIT
  auto socket = open_raw_can_socket(interface_name, setup);
  if (!socket) return Failure{std::move(socket).error()};
  return SocketCanBus(std::move(socket->fd), interface_name, filter);
}

SocketCanBus::SocketCanBus(UniqueFd fd, std::string_view interface_name, const IdFilter& filter) noexcept
    : fd_(std::move(fd)), name_length_(std::min(interface_name.size(), kMaxInterfaceNameLength)), filter_(filter) {
  std::copy_n(interface_name.begin(), name_length_, name_.begin());
}

SendStatus SocketCanBus::send(const CanFrame& frame) noexcept {
  if (!frame.is_valid()) {
    ++health_.tx_dropped;
    return SendStatus::invalid_frame;
  }
  // A bus-off controller cannot transmit; the kernel would only queue the frame until the
  // queue is full. Refuse at once and say why; a restart or any received frame lifts it.
  if (health_.bus_off) {
    ++health_.tx_dropped;
    return SendStatus::bus_off;
  }
  can_frame raw{};
  raw.can_id = frame.id;
  raw.len = frame.dlc;
  std::copy_n(frame.data.begin(), frame.dlc, raw.data);
  for (;;) {
    const ssize_t written = ::send(fd_.get(), &raw, sizeof raw, MSG_DONTWAIT);
    if (written == static_cast<ssize_t>(sizeof raw)) {
      ++health_.frames_sent;
      return SendStatus::ok;
    }
    const int os_error = written < 0 ? errno : EIO;  // a short write of a CAN frame: never seen
    if (os_error == EINTR) continue;
    ++health_.tx_dropped;
    health_.last_os_error = os_error;
    switch (os_error) {
      case EAGAIN:
#if EWOULDBLOCK != EAGAIN
      case EWOULDBLOCK:
#endif
      case ENOBUFS: return SendStatus::tx_buffer_full;
      case ENETDOWN: return SendStatus::interface_down;
      default: return SendStatus::error;
    }
  }
}

static_assert(sizeof(can_frame) == 16, "the receive batch holds struct can_frame");

ReceiveStatus SocketCanBus::receive(CanFrame& frame) noexcept {
  for (;;) {
    auto* message_ptr = batch_.next();
    if (message_ptr == nullptr) {
      // After the last frame of a short fetch the queue is known to be empty: say so without
      // asking the kernel again; the next call fetches anew.
      if (batch_.take_known_empty()) return ReceiveStatus::empty;
      if (pending_receive_error_ != 0) {
        // The error a waiting fetch met (wait_readable reported it as readable, like POLLERR).
        ++health_.receive_errors;
        health_.last_os_error = std::exchange(pending_receive_error_, 0);
        return ReceiveStatus::error;
      }
      int os_error = 0;
      if (!batch_.fetch(fd_.get(), os_error)) {
        if (os_error == 0) return ReceiveStatus::empty;
        ++health_.receive_errors;
        health_.last_os_error = os_error;
        return ReceiveStatus::error;
      }
      fetch_read_ns_ = -1;
      continue;
    }
    auto& message = *message_ptr;
    can_frame raw{};
    std::memcpy(&raw, message.bytes.data(), sizeof raw);

    msghdr header{};
    header.msg_control = message.control.data();
    header.msg_controllen = message.control_length;
    const ReceiveMetadata metadata = receive_metadata(header);
    if (metadata.has_drop_count) {
      // Unsigned difference: correct across the kernel counter's wrap-around.
      health_.rx_overflows += static_cast<std::uint32_t>(metadata.drop_count - kernel_drop_count_);
      kernel_drop_count_ = metadata.drop_count;
    }

    if (message.length != sizeof raw || raw.len > CAN_MAX_DLEN) {
      ++health_.frames_ignored;  // not a classical CAN frame (CAN FD frames are not enabled)
      continue;
    }
    if ((raw.can_id & CAN_ERR_FLAG) != 0U) {
      CanErrorFrame error;
      error.classes = raw.can_id & CAN_ERR_MASK;
      std::copy_n(raw.data, CAN_MAX_DLEN, error.data.begin());
      record_error_frame(error, health_);
      continue;
    }
    if ((raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0U ||
        !filter_.accepts(static_cast<std::uint16_t>(raw.can_id))) {
      ++health_.frames_ignored;
      continue;
    }

    frame.id = static_cast<std::uint16_t>(raw.can_id & CAN_SFF_MASK);
    frame.dlc = raw.len;
    frame.data = {};
    std::copy_n(raw.data, raw.len, frame.data.begin());
    // The kernel stamps every frame once SO_TIMESTAMPNS is set; the fallback reads the same
    // clock, once per fetch.
    if (metadata.has_timestamp) {
      frame.timestamp_ns = metadata.timestamp_ns;
    } else {
      if (fetch_read_ns_ < 0) fetch_read_ns_ = realtime_now_ns();
      frame.timestamp_ns = fetch_read_ns_;
    }
    record_data_frame_received(health_);
    return ReceiveStatus::frame;
  }
}

std::size_t SocketCanBus::send_many(std::span<const CanFrame> frames) noexcept {
  constexpr std::size_t kMaxBatch = 64;  // a lockstep burst (up to 48 frames) in one call
  std::size_t sent = 0;
  while (sent < frames.size()) {
    std::size_t n = std::min(kMaxBatch, frames.size() - sent);
    // Frames the single-frame path would refuse (invalid, bus-off) end the batch before them.
    for (std::size_t i = 0; i < n; ++i) {
      if (!frames[sent + i].is_valid() || health_.bus_off) {
        n = i;
        break;
      }
    }
    if (n == 0) {
      static_cast<void>(send(frames[sent]));  // refused and counted there, with its reason
      return sent;
    }
    std::array<can_frame, kMaxBatch> raws{};
    std::array<iovec, kMaxBatch> buffers{};
    std::array<mmsghdr, kMaxBatch> headers{};
    for (std::size_t i = 0; i < n; ++i) {
      const CanFrame& f = frames[sent + i];
      raws[i].can_id = f.id;
      raws[i].len = f.dlc;
      std::copy_n(f.data.begin(), f.dlc, raws[i].data);
      buffers[i] = {&raws[i], sizeof(can_frame)};
      headers[i].msg_hdr.msg_iov = &buffers[i];
      headers[i].msg_hdr.msg_iovlen = 1;
    }
    const int written = ::sendmmsg(fd_.get(), headers.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
    if (written <= 0) {
      // Let the single-frame path classify and count the refusal of the first frame.
      if (send(frames[sent]) != SendStatus::ok) return sent;
      ++sent;
      continue;
    }
    health_.frames_sent += static_cast<std::uint64_t>(written);
    sent += static_cast<std::size_t>(written);
    if (static_cast<std::size_t>(written) < n) {
      if (send(frames[sent]) != SendStatus::ok) return sent;
      ++sent;
    }
  }
  return sent;
}

WaitStatus SocketCanBus::wait_readable(std::int64_t timeout_ns) noexcept {
  // Fetched, not handed out yet; or an error from the last fetch, which receive() reports.
  if (batch_.has_more() || pending_receive_error_ != 0) return WaitStatus::readable;
  // A poll, or a wait without limit: ppoll (a signal must end those too; a blocking receive
  // without a timeout would be restarted under SA_RESTART).
  if (timeout_ns <= 0) return wait_until_readable(fd_.get(), timeout_ns, health_.last_os_error);
  // The wait is the receive: one recvmmsg(2) that blocks up to SO_RCVTIMEO (set only when the
  // timeout changes) and fills the batch, instead of a ppoll(2) and then a recvmmsg(2).
  if (!receive_timeout_.set(fd_.get(), timeout_ns, health_.last_os_error)) return WaitStatus::error;
  int os_error = 0;
  switch (batch_.fetch_waiting(fd_.get(), os_error)) {
    case FetchStatus::fetched: fetch_read_ns_ = -1; return WaitStatus::readable;
    case FetchStatus::empty:
    case FetchStatus::interrupted: return WaitStatus::timeout;  // a signal ends the wait early, as ppoll's does
    case FetchStatus::failed: pending_receive_error_ = os_error; return WaitStatus::readable;
  }
  return WaitStatus::error;
}

}  // namespace hal::can
