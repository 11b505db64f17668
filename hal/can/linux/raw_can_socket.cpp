#include "hal/can/linux/raw_can_socket.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>
#include <utility>

#include "hal/can/can_frame.hpp"

namespace hal::can {

static_assert(kMaxInterfaceNameLength == IFNAMSIZ - 1);

namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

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

template <typename T>
int set_option(int fd, int level, int option, const T& value) noexcept {
  return ::setsockopt(fd, level, option, &value, sizeof value);
}

Failure<SocketCanOpenError> socket_failure(std::string_view name, int os_error) {
  using Code = SocketCanOpenError::Code;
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

/// The interface index of a CAN interface that is up, or the failure that says why not.
Result<int, SocketCanOpenError> usable_interface_index(int fd, const std::string& name) {
  using Code = SocketCanOpenError::Code;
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
  return interface_index;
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

Result<RawSocket, SocketCanOpenError> open_raw_can_socket(std::string_view interface_name,
                                                          const RawSocketSetup& setup) {
  if (interface_name.empty() || interface_name.size() > kMaxInterfaceNameLength ||
      interface_name.find('\0') != std::string_view::npos) {
    return open_failure(SocketCanOpenError::Code::invalid_interface_name, 0,
                        "invalid CAN interface name " + quoted(interface_name) + ": it must have 1 to " +
                            std::to_string(kMaxInterfaceNameLength) + " characters");
  }
  const std::string name(interface_name);
  const int fd = ::socket(PF_CAN, SOCK_RAW | (setup.blocking ? 0 : SOCK_NONBLOCK) | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return socket_failure(name, errno);
  RawSocket socket;
  socket.fd = UniqueFd(fd);  // closed on every early return
  auto interface_index = usable_interface_index(fd, name);
  if (!interface_index) return Failure{std::move(interface_index).error()};

  // Filters before bind(), so that not a single unwanted frame is queued in between.
  const auto filters_bytes = static_cast<socklen_t>(setup.filters.size() * sizeof(can_filter));
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, setup.filters.empty() ? nullptr : setup.filters.data(),
                   filters_bytes) < 0) {
    return system_failure("setsockopt(CAN_RAW_FILTER)", name, errno);
  }
  const can_err_mask_t error_mask = CAN_ERR_MASK;
  if (set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, error_mask) < 0) {
    return system_failure("setsockopt(CAN_RAW_ERR_FILTER)", name, errno);
  }
  const int loopback = setup.loopback ? 1 : 0;
  if (set_option(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, loopback) < 0) {
    return system_failure("setsockopt(CAN_RAW_LOOPBACK)", name, errno);
  }
  const int receive_own_messages = 0;
  if (set_option(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, receive_own_messages) < 0) {
    return system_failure("setsockopt(CAN_RAW_RECV_OWN_MSGS)", name, errno);
  }
  const int enable = 1;
  // A kernel without CAN FD refuses the option (ENOPROTOOPT); classical frames still arrive.
  socket.fd_frames_enabled = setup.fd_frames && set_option(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, enable) == 0;
  if (set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, enable) < 0) {
    return system_failure("setsockopt(SO_TIMESTAMPNS)", name, errno);
  }
  if (set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, enable) < 0) {
    return system_failure("setsockopt(SO_RXQ_OVFL)", name, errno);
  }
  // SO_RCVBUF is capped by net.core.rmem_max (about 200 kB, some 200 CAN frames); a process
  // with CAP_NET_ADMIN may go beyond it with SO_RCVBUFFORCE, which is tried first.
  if (setup.receive_buffer_bytes > 0 && set_option(fd, SOL_SOCKET, SO_RCVBUFFORCE, setup.receive_buffer_bytes) < 0 &&
      set_option(fd, SOL_SOCKET, SO_RCVBUF, setup.receive_buffer_bytes) < 0) {
    return system_failure("setsockopt(SO_RCVBUF)", name, errno);
  }

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = interface_index.value();
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    return system_failure("bind", name, errno);
  }
  return socket;
}

ReceiveMetadata receive_metadata(msghdr& header) noexcept {
  ReceiveMetadata metadata;
  for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(&header, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      metadata.timestamp_ns =
          static_cast<std::int64_t>(stamp.tv_sec) * kNanosecondsPerSecond + static_cast<std::int64_t>(stamp.tv_nsec);
      metadata.has_timestamp = true;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&metadata.drop_count, CMSG_DATA(c), sizeof metadata.drop_count);
      metadata.has_drop_count = true;
    }
  }
  return metadata;
}

WaitStatus wait_until_readable(int fd, std::int64_t timeout_ns, int& os_error) noexcept {
  pollfd descriptor{fd, POLLIN, 0};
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
    os_error = errno;
    return WaitStatus::error;
  }
  return ready > 0 ? WaitStatus::readable : WaitStatus::timeout;
}

void UniqueFd::reset() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

FetchStatus receive_messages(int fd, std::span<unsigned char* const> frames, std::size_t frame_bytes,
                             std::span<unsigned char* const> controls, std::span<std::size_t> lengths,
                             std::span<std::size_t> control_lengths, bool wait_for_first, std::size_t& count,
                             int& os_error) noexcept {
  // The largest batch the two users fetch; the headers live on the stack.
  constexpr std::size_t kMaxBatch = 64;
  std::array<mmsghdr, kMaxBatch> headers{};
  std::array<iovec, kMaxBatch> buffers{};
  const std::size_t n = std::min({kMaxBatch, frames.size(), controls.size(), lengths.size(), control_lengths.size()});
  for (std::size_t i = 0; i < n; ++i) {
    buffers[i] = {frames[i], frame_bytes};
    headers[i].msg_hdr.msg_iov = &buffers[i];
    headers[i].msg_hdr.msg_iovlen = 1;
    headers[i].msg_hdr.msg_control = controls[i];
    headers[i].msg_hdr.msg_controllen = kAncillaryBytes;
  }
  // Waiting: block for the first message (up to SO_RCVTIMEO), then take what is queued.
  const int flags = wait_for_first ? MSG_WAITFORONE : MSG_DONTWAIT;
  count = 0;
  for (;;) {
    const int received = ::recvmmsg(fd, headers.data(), static_cast<unsigned>(n), flags, nullptr);
    if (received > 0) {
      count = static_cast<std::size_t>(received);
      for (std::size_t i = 0; i < count; ++i) {
        lengths[i] = headers[i].msg_len;
        control_lengths[i] = headers[i].msg_hdr.msg_controllen;
      }
      return FetchStatus::fetched;
    }
    if (received == 0) return FetchStatus::empty;  // not for datagram sockets; for safety
    if (errno == EINTR) {
      if (wait_for_first) return FetchStatus::interrupted;  // a signal ends a wait, like ppoll's
      continue;
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK) return FetchStatus::empty;
    os_error = errno;
    return FetchStatus::failed;
  }
}

bool ReceiveTimeout::set(int fd, std::int64_t timeout_ns, int& os_error) noexcept {
  constexpr std::int64_t kNanosecondsPerMicrosecond = 1'000;
  constexpr std::int64_t kMaxMicroseconds = 86'400LL * 1'000'000;  // a day: "no limit" is the caller's other path
  const std::int64_t wanted_us =
      std::clamp((std::max<std::int64_t>(timeout_ns, 1) + kNanosecondsPerMicrosecond - 1) / kNanosecondsPerMicrosecond,
                 std::int64_t{1}, kMaxMicroseconds);
  if (wanted_us == current_us_) return true;
  timeval value{};
  value.tv_sec = static_cast<time_t>(wanted_us / 1'000'000);
  value.tv_usec = static_cast<suseconds_t>(wanted_us % 1'000'000);
  if (::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &value, sizeof value) < 0) {
    os_error = errno;
    return false;
  }
  current_us_ = wanted_us;
  ++changes_;
  return true;
}

std::int64_t realtime_now_ns() noexcept {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNanosecondsPerSecond + static_cast<std::int64_t>(now.tv_nsec);
}

}  // namespace hal::can
