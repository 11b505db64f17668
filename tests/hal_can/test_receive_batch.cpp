// The receive path of SocketCanBus::wait_readable without a CAN interface (label unit): the
// ReceiveBatch's waiting fetch (one blocking recvmmsg with MSG_WAITFORONE under SO_RCVTIMEO)
// and the ReceiveTimeout that sets the option only when it changes, on a datagram socket pair
// (AF_UNIX, SOCK_DGRAM), which queues and hands out datagrams as a CAN_RAW socket does. What
// only CAN has (error frames, the filter, the interface going down) is tested over vcan0 in
// test_socket_can_bus.cpp (label hil).
//
// No assertion here is about time: a timeout is only the way a wait ends, and the waits that
// must end otherwise have a 10 s timeout against a hang.
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <thread>
#include <unistd.h>

#include "hal/can/linux/raw_can_socket.hpp"

namespace hal::can {

void PrintTo(FetchStatus status, std::ostream* out) {
  switch (status) {
    case FetchStatus::fetched: *out << "fetched"; return;
    case FetchStatus::empty: *out << "empty"; return;
    case FetchStatus::interrupted: *out << "interrupted"; return;
    case FetchStatus::failed: *out << "failed"; return;
  }
  *out << "FetchStatus(" << static_cast<int>(status) << ")";
}

namespace {

constexpr std::int64_t kAgainstAHangNs = 10'000'000'000;
constexpr std::int64_t kShortTimeoutNs = 20'000'000;
constexpr std::size_t kCapacity = 8;
constexpr std::size_t kFrameBytes = 16;  // struct can_frame
using Batch = ReceiveBatch<kCapacity, kFrameBytes>;

/// A connected pair of blocking datagram sockets: [0] receives, [1] sends.
class SocketPair {
 public:
  SocketPair() {
    std::array<int, 2> fds{-1, -1};
    if (::socketpair(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0, fds.data()) == 0) {
      receiver_ = UniqueFd(fds[0]);
      sender_ = UniqueFd(fds[1]);
    }
  }
  [[nodiscard]] bool ok() const { return receiver_.get() >= 0; }
  [[nodiscard]] int receiver() const { return receiver_.get(); }
  /// A 16-byte datagram whose first byte is `tag`.
  bool send(unsigned char tag) const {
    std::array<unsigned char, kFrameBytes> bytes{};
    bytes[0] = tag;
    return ::send(sender_.get(), bytes.data(), bytes.size(), MSG_DONTWAIT) == static_cast<ssize_t>(bytes.size());
  }

 private:
  UniqueFd receiver_;
  UniqueFd sender_;
};

/// The receive timeout the kernel reports for `fd`, microseconds.
std::int64_t kernel_timeout_us(int fd) {
  timeval value{};
  socklen_t length = sizeof value;
  if (::getsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &value, &length) != 0) return -1;
  return static_cast<std::int64_t>(value.tv_sec) * 1'000'000 + value.tv_usec;
}

TEST(ReceiveTimeout, IsSetOnlyWhenItChangesAndRoundedUpToWholeMicroseconds) {
  const SocketPair pair;
  ASSERT_TRUE(pair.ok()) << std::strerror(errno);
  ReceiveTimeout timeout;
  int os_error = 0;
  EXPECT_EQ(timeout.current_us(), 0);
  ASSERT_TRUE(timeout.set(pair.receiver(), 200'000'000, os_error)) << std::strerror(os_error);
  // The kernel keeps it in scheduler ticks: what it reports is rounded up to one, never down.
  EXPECT_GE(kernel_timeout_us(pair.receiver()), 200'000);
  EXPECT_LT(kernel_timeout_us(pair.receiver()), 200'000 + 10'001);
  EXPECT_EQ(timeout.changes(), 1U);
  for (int wait = 0; wait < 100; ++wait) ASSERT_TRUE(timeout.set(pair.receiver(), 200'000'000, os_error));
  EXPECT_EQ(timeout.changes(), 1U) << "a hundred waits with the same timeout: one setsockopt";

  ASSERT_TRUE(timeout.set(pair.receiver(), 1'500'001, os_error));
  EXPECT_EQ(timeout.current_us(), 1'501) << "rounded up: a wait never ends early";
  EXPECT_GE(kernel_timeout_us(pair.receiver()), 1'501);
  ASSERT_TRUE(timeout.set(pair.receiver(), 1, os_error));
  EXPECT_EQ(timeout.current_us(), 1) << "the shortest timeout is 1 us, never 0 (which the kernel takes as none)";
  ASSERT_TRUE(timeout.set(pair.receiver(), 3'000'000'000'000'000, os_error));
  EXPECT_EQ(timeout.current_us(), 86'400'000'000) << "capped at a day";
  EXPECT_EQ(timeout.changes(), 4U);
}

TEST(ReceiveTimeout, AFailingSetsockoptIsReportedAndChangesNothing) {
  ReceiveTimeout timeout;
  int os_error = 0;
  EXPECT_FALSE(timeout.set(-1, 5'000'000, os_error));
  EXPECT_EQ(os_error, EBADF);
  EXPECT_EQ(timeout.current_us(), 0);
  EXPECT_EQ(timeout.changes(), 0U);
}

TEST(ReceiveBatchWaiting, ATimeoutWithNothingQueuedFetchesNothing) {
  const SocketPair pair;
  ASSERT_TRUE(pair.ok());
  ReceiveTimeout timeout;
  int os_error = 0;
  ASSERT_TRUE(timeout.set(pair.receiver(), kShortTimeoutNs, os_error));
  Batch batch;
  EXPECT_EQ(batch.fetch_waiting(pair.receiver(), os_error), FetchStatus::empty);
  EXPECT_EQ(os_error, 0) << "a timeout is no error";
  EXPECT_FALSE(batch.has_more());
  EXPECT_EQ(batch.next(), nullptr);
  EXPECT_FALSE(batch.take_known_empty()) << "nothing was fetched, so nothing is known about the queue";
}

TEST(ReceiveBatchWaiting, EverythingQueuedIsTakenInOneCallAndHandedOutInOrder) {
  const SocketPair pair;
  ASSERT_TRUE(pair.ok());
  for (unsigned char tag = 1; tag <= 5; ++tag) ASSERT_TRUE(pair.send(tag));
  ReceiveTimeout timeout;
  int os_error = 0;
  ASSERT_TRUE(timeout.set(pair.receiver(), kAgainstAHangNs, os_error));
  Batch batch;
  ASSERT_EQ(batch.fetch_waiting(pair.receiver(), os_error), FetchStatus::fetched);
  for (unsigned char tag = 1; tag <= 5; ++tag) {
    Batch::Message* m = batch.next();
    ASSERT_NE(m, nullptr) << "datagram " << int{tag};
    EXPECT_EQ(m->bytes[0], tag);
    EXPECT_EQ(m->length, kFrameBytes);
  }
  EXPECT_EQ(batch.next(), nullptr);
  EXPECT_TRUE(batch.take_known_empty()) << "5 of 8: the queue was empty behind them";
  EXPECT_FALSE(batch.take_known_empty()) << "said once";
}

TEST(ReceiveBatchWaiting, AFullBatchLeavesTheRestQueuedForTheNextFetch) {
  const SocketPair pair;
  ASSERT_TRUE(pair.ok());
  for (unsigned char tag = 0; tag < kCapacity + 3; ++tag) ASSERT_TRUE(pair.send(tag));
  ReceiveTimeout timeout;
  int os_error = 0;
  ASSERT_TRUE(timeout.set(pair.receiver(), kAgainstAHangNs, os_error));
  Batch batch;
  ASSERT_EQ(batch.fetch_waiting(pair.receiver(), os_error), FetchStatus::fetched);
  std::size_t handed_out = 0;
  while (Batch::Message* m = batch.next()) {
    EXPECT_EQ(m->bytes[0], handed_out);
    ++handed_out;
  }
  EXPECT_EQ(handed_out, kCapacity);
  EXPECT_FALSE(batch.take_known_empty()) << "a full batch says nothing about what is behind it";
  ASSERT_EQ(batch.fetch_waiting(pair.receiver(), os_error), FetchStatus::fetched);
  while (Batch::Message* m = batch.next()) {
    EXPECT_EQ(m->bytes[0], handed_out);
    ++handed_out;
  }
  EXPECT_EQ(handed_out, kCapacity + 3);
  EXPECT_TRUE(batch.take_known_empty());
}

TEST(ReceiveBatchWaiting, ADatagramArrivingDuringTheWaitEndsIt) {
  const SocketPair pair;
  ASSERT_TRUE(pair.ok());
  ReceiveTimeout timeout;
  int os_error = 0;
  ASSERT_TRUE(timeout.set(pair.receiver(), kAgainstAHangNs, os_error));
  std::thread sender([&pair] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    static_cast<void>(pair.send(42));
  });
  Batch batch;
  const FetchStatus status = batch.fetch_waiting(pair.receiver(), os_error);
  sender.join();
  ASSERT_EQ(status, FetchStatus::fetched);
  Batch::Message* m = batch.next();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->bytes[0], 42);
}

std::atomic<int> g_signals_seen{0};
void count_signal(int /*signal*/) { g_signals_seen.fetch_add(1); }

TEST(ReceiveBatchWaiting, ASignalEndsTheWaitEvenUnderSaRestart) {
  // SA_RESTART, as std::signal installs the stop handlers (hal/os/stop_signal): a socket with a
  // receive timeout is not restarted after a handler (signal(7)), so the wait ends with
  // `interrupted` and the node can look at its stop flag.
  const SocketPair pair;
  ASSERT_TRUE(pair.ok());
  struct sigaction action {};
  action.sa_handler = count_signal;
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  ASSERT_EQ(::sigaction(SIGUSR1, &action, &previous), 0);
  ReceiveTimeout timeout;
  int os_error = 0;
  ASSERT_TRUE(timeout.set(pair.receiver(), kAgainstAHangNs, os_error));
  std::atomic<bool> done{false};
  const pthread_t waiter = ::pthread_self();
  // Signals until the wait has ended: one sent before the wait began would be missed.
  std::thread signaller([&done, waiter] {
    while (!done.load()) {
      ::pthread_kill(waiter, SIGUSR1);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  Batch batch;
  const FetchStatus status = batch.fetch_waiting(pair.receiver(), os_error);
  done.store(true);
  signaller.join();
  ::sigaction(SIGUSR1, &previous, nullptr);
  EXPECT_EQ(status, FetchStatus::interrupted);
  EXPECT_GT(g_signals_seen.load(), 0);
  EXPECT_FALSE(batch.has_more());
}

TEST(ReceiveBatchWaiting, AFailingReceiveReportsItsErrno) {
  std::array<int, 2> pipe_fds{-1, -1};
  ASSERT_EQ(::pipe(pipe_fds.data()), 0);
  const UniqueFd read_end(pipe_fds[0]);
  const UniqueFd write_end(pipe_fds[1]);
  Batch batch;
  int os_error = 0;
  EXPECT_EQ(batch.fetch_waiting(read_end.get(), os_error), FetchStatus::failed);
  EXPECT_EQ(os_error, ENOTSOCK);
  EXPECT_FALSE(batch.has_more());
}

TEST(ReceiveBatch, TheNonBlockingFetchNeverWaitsOnABlockingSocket) {
  // SocketCanBus's socket is blocking (for the waiting fetch); receive() still must not wait.
  const SocketPair pair;
  ASSERT_TRUE(pair.ok());
  Batch batch;
  int os_error = 0;
  EXPECT_FALSE(batch.fetch(pair.receiver(), os_error)) << "an empty queue: nothing, at once";
  EXPECT_EQ(os_error, 0);
  ASSERT_TRUE(pair.send(7));
  ASSERT_TRUE(batch.fetch(pair.receiver(), os_error));
  ASSERT_NE(batch.next(), nullptr);
  EXPECT_TRUE(batch.take_known_empty());
}

}  // namespace
}  // namespace hal::can
