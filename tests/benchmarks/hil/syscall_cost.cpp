// syscall_cost: what one system call costs where it runs (host, or user-mode Linux inside
// tools/vcan-sandbox). Compiled and run by tests/benchmarks/hil/syscall-cost; standalone on
// purpose (no project headers), so anyone can rebuild it with one g++ line.
//
// Why: the HIL loop's speed in lockstep is bounded by its system calls per sample period
// (clock reads, ppoll, recvmmsg, sendmmsg on both processes). Under UML every system call is
// trapped by the host through ptrace and costs tens of microseconds instead of a fraction of one,
// so this figure times the number of calls is the first-order model of the round trip.
//
// Each call is timed in batches: the elapsed CLOCK_MONOTONIC time of one batch divided by its
// calls. The two clock reads per batch add 2/calls_per_batch clock reads to each figure (0.4 %
// with the default 500). Output, one line per call: name, median, min and max over the batches
// of the cost per call in microseconds (machine-readable: "name median_us min_us max_us").
//
// The last two lines are round trips between two processes (one byte over a pipe, one CAN frame
// each way over IFACE), timed in batches of a tenth as many: each is two writes, two blocking
// reads and two switches between the processes, the pattern of one lockstep exchange between
// excavator-controller and excavator-plant. Round trip minus four system calls, halved, is the
// cost of one switch between processes, which under UML is a switch of host processes.
//
// Usage: syscall_cost [--iface IFACE] [--batches N] [--calls-per-batch N]
//   Without a CAN interface (the host here has no CAN) the CAN calls are reported as "n/a".

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <string>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

struct Options {
  std::string iface = "vcan0";
  int batches = 20;
  int calls_per_batch = 500;
};

double monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

// Median, min and max per-call cost over the batches, in microseconds.
void time_call(const char* name, const Options& opt, const std::function<void()>& call, int calls_per_batch) {
  std::vector<double> per_call_us;
  per_call_us.reserve(static_cast<std::size_t>(opt.batches));
  call();  // first touch (page faults, lazy binding) outside the measurement
  for (int b = 0; b < opt.batches; ++b) {
    const double start_us = monotonic_us();
    for (int i = 0; i < calls_per_batch; ++i) call();
    per_call_us.push_back((monotonic_us() - start_us) / calls_per_batch);
  }
  std::sort(per_call_us.begin(), per_call_us.end());
  const std::size_t n = per_call_us.size();
  const double median = n % 2 == 1 ? per_call_us[n / 2] : 0.5 * (per_call_us[n / 2 - 1] + per_call_us[n / 2]);
  std::printf("%-32s %10.3f %10.3f %10.3f\n", name, median, per_call_us.front(), per_call_us.back());
}

void time_call(const char* name, const Options& opt, const std::function<void()>& call) {
  time_call(name, opt, call, opt.calls_per_batch);
}

// A child process that answers every message with one of its own until it is killed; the
// parent's `round_trip` sends one and waits for the answer.
struct Echo {
  pid_t child = -1;
  ~Echo() {
    if (child > 0) {
      kill(child, SIGKILL);
      waitpid(child, nullptr, 0);
    }
  }
};

void time_pipe_round_trip(const Options& opt) {
  int to_child[2];
  int to_parent[2];
  if (pipe(to_child) < 0 || pipe(to_parent) < 0) {
    std::printf("%-32s %10s\n", "pipe round trip (2 processes)", "n/a");
    return;
  }
  Echo echo;
  echo.child = fork();
  if (echo.child == 0) {
    char byte = 0;
    while (read(to_child[0], &byte, 1) == 1 && write(to_parent[1], &byte, 1) == 1) {
    }
    _exit(0);
  }
  char byte = 1;
  time_call(
      "pipe round trip (2 processes)", opt,
      [&] {
        if (write(to_child[1], &byte, 1) != 1 || read(to_parent[0], &byte, 1) != 1) std::exit(1);
      },
      std::max(1, opt.calls_per_batch / 10));
}

void not_available(const char* name, const char* why) {
  std::printf("%-32s %10s %10s %10s  (%s)\n", name, "n/a", "n/a", "n/a", why);
}

// A raw CAN socket on IFACE, or -1. `receive_nothing` installs an empty filter list, so the
// socket never queues a frame: recvmmsg and ppoll on it measure the empty-queue path the
// loops take when they drain a socket.
// `only_id` >= 0: receive that one ID only.
int open_can(const std::string& iface, bool receive_nothing, int only_id = -1) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return -1;
  ifreq request{};
  std::strncpy(request.ifr_name, iface.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &request) < 0) {
    close(fd);
    return -1;
  }
  if (receive_nothing && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) < 0) {
    close(fd);
    return -1;
  }
  if (only_id >= 0) {
    const can_filter filter{static_cast<canid_t>(only_id), CAN_SFF_MASK};
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter) < 0) {
      close(fd);
      return -1;
    }
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = request.ifr_ifindex;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    close(fd);
    return -1;
  }
  return fd;
}

Options parse(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--iface" && has_value) {
      opt.iface = argv[++i];
    } else if (arg == "--batches" && has_value) {
      opt.batches = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--calls-per-batch" && has_value) {
      opt.calls_per_batch = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: syscall_cost [--iface IFACE] [--batches N] [--calls-per-batch N]\n");
      std::exit(arg == "--help" ? 0 : 2);
    }
  }
  return opt;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  std::printf("# per-call cost in microseconds: %d batches of %d calls\n", opt.batches, opt.calls_per_batch);
  std::printf("%-32s %10s %10s %10s\n", "# call", "median_us", "min_us", "max_us");

  volatile long sink = 0;
  time_call("clock_gettime(CLOCK_MONOTONIC)", opt, [&] {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    sink = sink + ts.tv_nsec;
  });
  // getppid through syscall(2): never cached or answered in user space, the bare trap cost.
  time_call("getppid", opt, [&] { sink = sink + syscall(SYS_getppid); });
  time_pipe_round_trip(opt);

  const int tx = open_can(opt.iface, false);
  const int rx = open_can(opt.iface, true);
  if (tx < 0 || rx < 0) {
    const char* why = "no CAN interface here; run inside tools/vcan-sandbox";
    not_available("send(CAN frame)", why);
    not_available("sendmmsg(10 CAN frames)", why);
    not_available("recvmmsg(empty queue)", why);
    not_available("ppoll(timeout 0)", why);
    not_available("vcan round trip (2 processes)", why);
    return 0;
  }
  can_frame frame{};
  frame.can_id = 0x7FF;  // outside every ID of hal/excavator.dbc
  frame.len = 8;
  time_call("send(CAN frame)", opt, [&] { sink = sink + send(tx, &frame, sizeof frame, MSG_DONTWAIT); });

  // The controller's SYNC burst: ten frames in one call (hal/can SocketCanBus::send_many).
  std::array<can_frame, 10> burst{};
  std::array<iovec, 10> burst_iov{};
  std::array<mmsghdr, 10> burst_headers{};
  for (std::size_t i = 0; i < burst.size(); ++i) {
    burst[i] = frame;
    burst_iov[i] = {&burst[i], sizeof(can_frame)};
    burst_headers[i].msg_hdr.msg_iov = &burst_iov[i];
    burst_headers[i].msg_hdr.msg_iovlen = 1;
  }
  time_call("sendmmsg(10 CAN frames)", opt, [&] {
    sink = sink + sendmmsg(tx, burst_headers.data(), static_cast<unsigned>(burst_headers.size()), MSG_DONTWAIT);
  });

  std::array<can_frame, 8> inbox{};
  std::array<iovec, 8> inbox_iov{};
  std::array<mmsghdr, 8> inbox_headers{};
  for (std::size_t i = 0; i < inbox.size(); ++i) {
    inbox_iov[i] = {&inbox[i], sizeof(can_frame)};
    inbox_headers[i].msg_hdr.msg_iov = &inbox_iov[i];
    inbox_headers[i].msg_hdr.msg_iovlen = 1;
  }
  time_call("recvmmsg(empty queue)", opt, [&] {
    sink =
        sink + recvmmsg(rx, inbox_headers.data(), static_cast<unsigned>(inbox_headers.size()), MSG_DONTWAIT, nullptr);
  });
  pollfd descriptor{rx, POLLIN, 0};
  const timespec zero{};
  time_call("ppoll(timeout 0)", opt, [&] { sink = sink + ppoll(&descriptor, 1, &zero, nullptr); });
  close(tx);
  close(rx);

  // IDs 0x7F0 (to the child) and 0x7F1 (back), outside hal/excavator.dbc; blocking reads.
  const int parent_fd = open_can(opt.iface, false, 0x7F1);
  const int child_fd = open_can(opt.iface, false, 0x7F0);
  if (parent_fd < 0 || child_fd < 0) {
    not_available("vcan round trip (2 processes)", "cannot open the CAN sockets");
    return 0;
  }
  Echo echo;
  echo.child = fork();
  if (echo.child == 0) {
    can_frame message{};
    while (recv(child_fd, &message, sizeof message, 0) == static_cast<ssize_t>(sizeof message)) {
      message.can_id = 0x7F1;
      if (send(child_fd, &message, sizeof message, 0) != static_cast<ssize_t>(sizeof message)) break;
    }
    _exit(0);
  }
  can_frame ping{};
  ping.len = 8;
  time_call(
      "vcan round trip (2 processes)", opt,
      [&] {
        ping.can_id = 0x7F0;
        if (send(parent_fd, &ping, sizeof ping, 0) != static_cast<ssize_t>(sizeof ping) ||
            recv(parent_fd, &ping, sizeof ping, 0) != static_cast<ssize_t>(sizeof ping)) {
          std::exit(1);
        }
      },
      std::max(1, opt.calls_per_batch / 10));
  return 0;
}
