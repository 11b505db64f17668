#include "hal/can/linux/socket_can_bus.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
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
static_assert(kMaxInterfaceNameLength == IFNAMSIZ - 1);
static_assert(kMaxDataLength == CAN_MAX_DLEN);

namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

/// A kernel filter entry that passes exactly one standard data frame identifier: the mask
/// covers the EFF and RTR flags too, so extended and remote frames with the same low bits fail.
constexpr canid_t kStandardDataFrameMask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;

std::string quoted(std::string_view name) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "'" + std::string.
  std::string text;
  text.reserve(name.size() + 2);
  text += '\'';
  text += name;
  text += '\'';
  return text;
}

Failure<SocketCanOpenError> open_failure(SocketCanOpenError::Code code, int os_error, std::string message) {
  return Failure{SocketCanOpenError{code, os_error, std::move(message)}};
}

Failure<SocketCanOpenError> system_failure(std::string_view call, std::string_view name, int os_error) {
  return open_failure(SocketCanOpenError::Code::system_error, os_error,
                      std::string(call) + " on CAN interface " + quoted(name) + " failed: " + std::strerror(os_error));
}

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

template <typename T>
int set_option(int fd, int level, int option, const T& value) noexcept {
  return ::setsockopt(fd, level, option, &value, sizeof value);
}

std::int64_t realtime_now_ns() noexcept {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNanosecondsPerSecond + static_cast<std::int64_t>(now.tv_nsec);
}

}  // namespace

std::string_view to_string(SocketCanOpenError::Code code) noexcept {
  using Code = SocketCanOpenError::Code;
  switch (code) {
    case Code::invalid_interface_name: return "invalid_interface_name";
    case Code::no_can_support: return "no_can_support";
    case Code::no_raw_can_support: return "no_raw_can_support";
    case Code::no_such_interface: return "no_such_interface";
    case Code::not_a_can_interface: return "not_a_can_interface";
    case Code::interface_down: return "interface_down";
    case Code::system_error: return "system_error";
  }
  return "unknown";
}

Result<SocketCanBus, SocketCanOpenError> SocketCanBus::open(std::string_view interface_name, const IdFilter& filter,
                                                            const SocketCanOptions& options) {
  using Code = SocketCanOpenError::Code;
  if (interface_name.empty() || interface_name.size() > kMaxInterfaceNameLength ||
      interface_name.find('\0') != std::string_view::npos) {
    return open_failure(Code::invalid_interface_name, 0,
                        "invalid CAN interface name " + quoted(interface_name) + ": it must have 1 to " +
                            std::to_string(kMaxInterfaceNameLength) + " characters");
  }
  const std::string name(interface_name);

  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int os_error = errno;
    if (os_error == EAFNOSUPPORT) {
      return open_failure(Code::no_can_support, os_error,
                          "cannot open CAN interface " + quoted(name) +
                              ": socket(PF_CAN) failed with EAFNOSUPPORT: the kernel has no CAN support; "
                              "run under tools/vcan-sandbox");
    }
    if (os_error == EPROTONOSUPPORT) {
      return open_failure(Code::no_raw_can_support, os_error,
                          "cannot open CAN interface " + quoted(name) +
                              ": the kernel has CAN but no raw CAN sockets (load the can-raw module: "
                              "modprobe can-raw), or run under tools/vcan-sandbox");
    }
    return system_failure("socket(PF_CAN, SOCK_RAW, CAN_RAW)", name, os_error);
  }
  // From here on the socket is owned by `bus`, which closes it on every early return.
  SocketCanBus bus(fd, interface_name, filter);

  ifreq request{};
  std::copy(name.begin(), name.end(), request.ifr_name);
  if (::ioctl(fd, SIOCGIFINDEX, &request) < 0) {
    const int os_error = errno;
    if (os_error == ENODEV) {
      return open_failure(Code::no_such_interface, os_error,
                          "no network interface named " + quoted(name) + " (create it with 'ip link add dev " + name +
                              " type vcan && ip link set up " + name +
                              "', or run under tools/vcan-sandbox, which provides vcan0)");
    }
    return system_failure("ioctl(SIOCGIFINDEX)", name, os_error);
  }
  const int interface_index = request.ifr_ifindex;

  if (::ioctl(fd, SIOCGIFHWADDR, &request) < 0) return system_failure("ioctl(SIOCGIFHWADDR)", name, errno);
  if (request.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    return open_failure(Code::not_a_can_interface, 0, "network interface " + quoted(name) + " is not a CAN interface");
  }
  if (::ioctl(fd, SIOCGIFFLAGS, &request) < 0) return system_failure("ioctl(SIOCGIFFLAGS)", name, errno);
  if ((request.ifr_flags & IFF_UP) == 0) {
    return open_failure(Code::interface_down, 0,
                        "CAN interface " + quoted(name) + " is down (bring it up: ip link set up " + name + ")");
  }

  // Filters before bind(), so that not a single unwanted frame is queued in between.
  const std::vector<can_filter> filters = kernel_filters(filter);
  const auto filters_bytes = static_cast<socklen_t>(filters.size() * sizeof(can_filter));
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.empty() ? nullptr : filters.data(), filters_bytes) < 0) {
    return system_failure("setsockopt(CAN_RAW_FILTER)", name, errno);
  }
  const can_err_mask_t error_mask = CAN_ERR_MASK;
  if (set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, error_mask) < 0) {
    return system_failure("setsockopt(CAN_RAW_ERR_FILTER)", name, errno);
  }
  const int loopback = options.loopback ? 1 : 0;
  if (set_option(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, loopback) < 0) {
    return system_failure("setsockopt(CAN_RAW_LOOPBACK)", name, errno);
  }
  const int receive_own_messages = 0;
  if (set_option(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, receive_own_messages) < 0) {
    return system_failure("setsockopt(CAN_RAW_RECV_OWN_MSGS)", name, errno);
  }
  const int enable = 1;
  if (set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, enable) < 0) {
    return system_failure("setsockopt(SO_TIMESTAMPNS)", name, errno);
  }
  if (set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, enable) < 0) {
    return system_failure("setsockopt(SO_RXQ_OVFL)", name, errno);
  }
  // SO_RCVBUF is capped by net.core.rmem_max (about 200 kB, some 200 CAN frames); a process
  // with CAP_NET_ADMIN may go beyond it with SO_RCVBUFFORCE, which is tried first.
  if (options.receive_buffer_bytes > 0 &&
      set_option(fd, SOL_SOCKET, SO_RCVBUFFORCE, options.receive_buffer_bytes) < 0 &&
      set_option(fd, SOL_SOCKET, SO_RCVBUF, options.receive_buffer_bytes) < 0) {
    return system_failure("setsockopt(SO_RCVBUF)", name, errno);
  }

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = interface_index;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    return system_failure("bind", name, errno);
  }
  return bus;
}

SocketCanBus::SocketCanBus(int fd, std::string_view interface_name, const IdFilter& filter) noexcept
    : fd_(fd), name_length_(std::min(interface_name.size(), kMaxInterfaceNameLength)), filter_(filter) {
  std::copy_n(interface_name.begin(), name_length_, name_.begin());
}

SocketCanBus::~SocketCanBus() { close_socket(); }

SocketCanBus::SocketCanBus(SocketCanBus&& other) noexcept
    : CanBus(std::move(other)),
      fd_(std::exchange(other.fd_, -1)),
      name_(other.name_),
      name_length_(other.name_length_),
      filter_(other.filter_),
      health_(other.health_),
      kernel_drop_count_(other.kernel_drop_count_),
      batch_(other.batch_),
      batch_count_(std::exchange(other.batch_count_, 0)),
      batch_next_(std::exchange(other.batch_next_, 0)),
      batch_was_short_(other.batch_was_short_) {}

SocketCanBus& SocketCanBus::operator=(SocketCanBus&& other) noexcept {
  if (this != &other) {
    close_socket();
    fd_ = std::exchange(other.fd_, -1);
    name_ = other.name_;
    name_length_ = other.name_length_;
    filter_ = other.filter_;
    health_ = other.health_;
    kernel_drop_count_ = other.kernel_drop_count_;
    batch_ = other.batch_;
    batch_count_ = std::exchange(other.batch_count_, 0);
    batch_next_ = std::exchange(other.batch_next_, 0);
    batch_was_short_ = other.batch_was_short_;
  }
  return *this;
}

void SocketCanBus::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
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
    const ssize_t written = ::send(fd_, &raw, sizeof raw, MSG_DONTWAIT);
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

static_assert(sizeof(can_frame) == sizeof(can_frame_bytes), "can_frame_bytes must hold one struct can_frame");

bool SocketCanBus::fetch_batch() noexcept {
  std::array<mmsghdr, kReceiveBatch> headers{};
  std::array<iovec, kReceiveBatch> buffers{};
  for (std::size_t i = 0; i < kReceiveBatch; ++i) {
    buffers[i] = {batch_[i].raw.bytes.data(), sizeof(can_frame)};
    headers[i].msg_hdr.msg_iov = &buffers[i];
    headers[i].msg_hdr.msg_iovlen = 1;
    headers[i].msg_hdr.msg_control = batch_[i].control.data();
    headers[i].msg_hdr.msg_controllen = batch_[i].control.size();
  }
  for (;;) {
    const int received = ::recvmmsg(fd_, headers.data(), static_cast<unsigned>(kReceiveBatch), MSG_DONTWAIT, nullptr);
    if (received < 0) {
      const int os_error = errno;
      if (os_error == EINTR) continue;
      batch_count_ = batch_next_ = 0;
      if (os_error == EAGAIN || os_error == EWOULDBLOCK) return false;
      ++health_.receive_errors;
      health_.last_os_error = os_error;
      return false;
    }
    const auto count = static_cast<std::size_t>(received);
    for (std::size_t i = 0; i < count; ++i) {
      batch_[i].length = headers[i].msg_len;
      batch_[i].control_length = headers[i].msg_hdr.msg_controllen;
    }
    batch_count_ = count;
    batch_next_ = 0;
    batch_was_short_ = count < kReceiveBatch;
    return true;
  }
}

ReceiveStatus SocketCanBus::receive(CanFrame& frame) noexcept {
  for (;;) {
    if (batch_next_ == batch_count_) {
      if (batch_was_short_) {
        // The last fetch found the queue empty behind its frames: report it without asking
        // the kernel again; the next call fetches anew.
        batch_was_short_ = false;
        batch_count_ = batch_next_ = 0;
        return ReceiveStatus::empty;
      }
      const std::uint64_t errors_before = health_.receive_errors;
      if (!fetch_batch()) return health_.receive_errors != errors_before ? ReceiveStatus::error : ReceiveStatus::empty;
    }
    ReceivedMessage& message = batch_[batch_next_++];
    can_frame raw{};
    std::memcpy(&raw, message.raw.bytes.data(), sizeof raw);

    msghdr header{};
    header.msg_control = message.control.data();
    header.msg_controllen = message.control_length;
    std::int64_t timestamp_ns = 0;
    bool has_timestamp = false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(&header, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec stamp{};
        std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
        timestamp_ns =
            static_cast<std::int64_t>(stamp.tv_sec) * kNanosecondsPerSecond + static_cast<std::int64_t>(stamp.tv_nsec);
        has_timestamp = true;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        // Unsigned difference: correct across the kernel counter's wrap-around.
        health_.rx_overflows += static_cast<std::uint32_t>(drops - kernel_drop_count_);
        kernel_drop_count_ = drops;
      }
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
    // The kernel stamps every frame once SO_TIMESTAMPNS is set; the fallback reads the same clock.
    frame.timestamp_ns = has_timestamp ? timestamp_ns : realtime_now_ns();
    record_data_frame_received(health_);
    return ReceiveStatus::frame;
  }
}

std::size_t SocketCanBus::send_many(std::span<const CanFrame> frames) noexcept {
  constexpr std::size_t kMaxBatch = 16;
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
    const int written = ::sendmmsg(fd_, headers.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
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
  if (batch_next_ < batch_count_) return WaitStatus::readable;  // fetched, not handed out yet
  pollfd descriptor{fd_, POLLIN, 0};
  timespec timeout{};
  timespec* timeout_or_forever = nullptr;
  if (timeout_ns >= 0) {
    timeout.tv_sec = static_cast<time_t>(timeout_ns / kNanosecondsPerSecond);
    timeout.tv_nsec = static_cast<long>(timeout_ns % kNanosecondsPerSecond);
    timeout_or_forever = &timeout;
  }
  const int ready = ::ppoll(&descriptor, 1, timeout_or_forever, nullptr);
  if (ready < 0) {
    if (errno == EINTR) return WaitStatus::timeout;
    health_.last_os_error = errno;
    return WaitStatus::error;
  }
  // POLLERR counts as readable: receive() then reports the pending socket error.
  return ready > 0 ? WaitStatus::readable : WaitStatus::timeout;
}

}  // namespace hal::can
