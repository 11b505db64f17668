// SocketCanBus over a real SocketCAN interface (label hil). Run through tools/vcan-sandbox,
// which provides vcan0 (VCAN_SANDBOX_IFACE) on any Linux host; see CMakeLists.txt.
//
// The identifiers 0x6A0..0x6AF are this test's, so that it can share a host's vcan0 with other
// programs. Tests that fake controller errors or take interfaces down need a bus of their own
// (VCAN_SANDBOX=uml: each sandbox boots its own kernel) and are skipped elsewhere.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <string>
#include <unistd.h>
#include <vector>

#include "hal/can/candump_log.hpp"
#include "hal/can/linux/socket_can_bus.hpp"
#include "hal/os/allocation_counter.hpp"
#include "tests/hal_can/status_printing.hpp"

namespace hal::can {

void PrintTo(SocketCanOpenError::Code code, std::ostream* out) { *out << to_string(code); }

namespace {

constexpr std::int64_t kReceiveTimeoutNs = 10'000'000'000;  // only against a hang; never reached

std::string interface_name() {
  const char* name = std::getenv("VCAN_SANDBOX_IFACE");
  return name != nullptr ? name : "vcan0";
}

bool bus_is_private() {
  const char* mode = std::getenv("VCAN_SANDBOX");
  return mode != nullptr && std::string(mode) == "uml";
}

IdFilter only(std::initializer_list<std::uint16_t> ids) { return IdFilter::only(ids).value(); }

CanFrame frame(std::uint16_t id, std::initializer_list<std::uint8_t> bytes) {
  return make_frame(id, std::span<const std::uint8_t>(bytes.begin(), bytes.size()));
}

std::int64_t realtime_now_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

/// Waits (bounded) for a frame and takes it.
ReceiveStatus receive_next(SocketCanBus& bus, CanFrame& frame) {
  if (bus.wait_readable(kReceiveTimeoutNs) != WaitStatus::readable) return ReceiveStatus::empty;
  return bus.receive(frame);
}

std::vector<CanFrame> drain(SocketCanBus& bus) {
  std::vector<CanFrame> frames;
  CanFrame received;
  while (bus.receive(received) == ReceiveStatus::frame) frames.push_back(received);
  return frames;
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// True once some socket on the interface has a kernel receive filter for `id` with an
/// 11-bit mask, as candump sets for "ID:7FF" (/proc/net/can/rcvlist_fil lists them).
bool kernel_lists_filter(const std::string& iface, std::uint16_t id) {
  char id_hex[8];
  std::snprintf(id_hex, sizeof id_hex, "%03x", id);
  const std::regex entry("^ *" + iface + " +" + id_hex + " +000007ff ");
  std::ifstream list("/proc/net/can/rcvlist_fil");
  for (std::string line; std::getline(list, line);) {
    if (std::regex_search(line, entry)) return true;
  }
  return false;
}

// Opens `bus` or ends the test with the open error's message (ASSERT needs the test's body).
#define OPEN_OR_FAIL(bus, ...)                                           \
  auto bus##_opened = SocketCanBus::open(__VA_ARGS__);                   \
  ASSERT_TRUE(bus##_opened.has_value()) << bus##_opened.error().message; \
  SocketCanBus& bus = bus##_opened.value()

TEST(SocketCanBus, OpenNamesAMissingInterfaceAndTheRemedy) {
  const auto opened = SocketCanBus::open("nosuchcan7", IdFilter::all());
  ASSERT_FALSE(opened.has_value());
  EXPECT_EQ(opened.error().code, SocketCanOpenError::Code::no_such_interface) << opened.error().message;
  EXPECT_EQ(opened.error().os_error, ENODEV);
  EXPECT_NE(opened.error().message.find("'nosuchcan7'"), std::string::npos) << opened.error().message;
  EXPECT_NE(opened.error().message.find("tools/vcan-sandbox"), std::string::npos) << opened.error().message;
}

TEST(SocketCanBus, OpenRefusesAnInterfaceThatIsNotCan) {
  const auto opened = SocketCanBus::open("lo", IdFilter::all());
  ASSERT_FALSE(opened.has_value());
  EXPECT_EQ(opened.error().code, SocketCanOpenError::Code::not_a_can_interface) << opened.error().message;
}

TEST(SocketCanBus, OpenRefusesANameLinuxCannotHave) {
  const auto opened = SocketCanBus::open("sixteen_chars_16", IdFilter::all());
  ASSERT_FALSE(opened.has_value());
  EXPECT_EQ(opened.error().code, SocketCanOpenError::Code::invalid_interface_name) << opened.error().message;
}

TEST(SocketCanBus, AFrameSentOnOneSocketArrivesOnAnotherWithTheKernelsReceiveTime) {
  const std::string iface = interface_name();
  OPEN_OR_FAIL(sender, iface, IdFilter::all());
  OPEN_OR_FAIL(receiver, iface, only({0x6A0}));
  EXPECT_EQ(receiver.interface_name(), iface);

  const CanFrame sent = frame(0x6A0, {0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF});
  const std::int64_t before_ns = realtime_now_ns();
  ASSERT_EQ(sender.send(sent), SendStatus::ok);
  CanFrame got;
  ASSERT_EQ(receive_next(receiver, got), ReceiveStatus::frame);
  const std::int64_t after_ns = realtime_now_ns();

  EXPECT_TRUE(carry_same_message(got, sent));
  // The kernel stamps the frame on CLOCK_REALTIME between the send and our read of it.
  EXPECT_GE(got.timestamp_ns, before_ns);
  EXPECT_LE(got.timestamp_ns, after_ns);
  CanFrame own;
  EXPECT_EQ(sender.receive(own), ReceiveStatus::empty) << "CAN_RAW_RECV_OWN_MSGS is off";
}

TEST(SocketCanBus, ReceiveOnAnEmptyQueueReturnsEmptyAtOnce) {
  OPEN_OR_FAIL(receiver, interface_name(), only({0x6A5}));
  CanFrame untouched = frame(0x001, {0x42});
  EXPECT_EQ(receiver.receive(untouched), ReceiveStatus::empty);
  EXPECT_EQ(untouched, frame(0x001, {0x42})) << "an empty receive leaves the caller's frame alone";
  EXPECT_EQ(receiver.wait_readable(0), WaitStatus::timeout);
  EXPECT_EQ(receiver.health(), BusHealth{}) << "nothing happened, nothing counted";
}

TEST(SocketCanBus, KernelFiltersDropForeignExtendedAndRemoteFrames) {
  const std::string iface = interface_name();
  OPEN_OR_FAIL(sender, iface, IdFilter::none());
  OPEN_OR_FAIL(receiver, iface, only({0x6A1}));
  ASSERT_EQ(sender.send(frame(0x6A2, {0xEE})), SendStatus::ok);  // foreign identifier
  ASSERT_EQ(run("cansend " + iface + " 000006A1#EE"), 0);        // extended, same low bits
  ASSERT_EQ(run("cansend " + iface + " 6A1#R"), 0);              // remote request
  ASSERT_EQ(sender.send(frame(0x6A1, {0x01})), SendStatus::ok);
  ASSERT_EQ(run("cansend " + iface + " 6A3#EE"), 0);
  ASSERT_EQ(sender.send(frame(0x6A1, {0x02})), SendStatus::ok);

  CanFrame first;
  CanFrame second;
  ASSERT_EQ(receive_next(receiver, first), ReceiveStatus::frame);
  ASSERT_EQ(receive_next(receiver, second), ReceiveStatus::frame);
  EXPECT_EQ(first.id, 0x6A1);
  EXPECT_EQ(first.data[0], 0x01);
  EXPECT_EQ(second.id, 0x6A1);
  EXPECT_EQ(second.data[0], 0x02);
  EXPECT_TRUE(drain(receiver).empty());
  EXPECT_EQ(receiver.health().frames_received, 2U);
  EXPECT_EQ(receiver.health().frames_ignored, 0U) << "the kernel, not user space, did the filtering";
}

TEST(SocketCanBus, ReceivesAFrameSentByCansend) {
  const std::string iface = interface_name();
  OPEN_OR_FAIL(receiver, iface, only({0x6A3}));
  ASSERT_EQ(run("cansend " + iface + " 6A3#DEADBEEF"), 0);
  CanFrame got;
  ASSERT_EQ(receive_next(receiver, got), ReceiveStatus::frame);
  EXPECT_TRUE(carry_same_message(got, frame(0x6A3, {0xDE, 0xAD, 0xBE, 0xEF})));
  EXPECT_EQ(got.data, (std::array<std::uint8_t, 8>{0xDE, 0xAD, 0xBE, 0xEF, 0, 0, 0, 0}));
}

TEST(SocketCanBus, CandumpSeesOurFrameAndPrintsTheLineOurWriterFormats) {
  const std::string iface = interface_name();
  OPEN_OR_FAIL(sender, iface, IdFilter::none());
  OPEN_OR_FAIL(receiver, iface, only({0x6A4}));
  FILE* candump = popen(("timeout 20 candump -L -n 1 " + iface + ",6A4:7FF").c_str(), "r");
  ASSERT_NE(candump, nullptr);
  bool listening = false;
  for (int attempt = 0; attempt < 400 && !listening; ++attempt) {
    listening = kernel_lists_filter(iface, 0x6A4);
    if (!listening) usleep(25'000);
  }
  const CanFrame sent = frame(0x6A4, {0x00, 0x7F, 0x80, 0xFF});
  if (listening) {
    EXPECT_EQ(sender.send(sent), SendStatus::ok);
  }
  char line[256] = {};
  const bool got_line = std::fgets(line, sizeof line, candump) != nullptr;
  pclose(candump);
  ASSERT_TRUE(listening) << "candump did not set its filter within 10 s";
  ASSERT_TRUE(got_line) << "candump printed nothing: the frame did not loop back to other sockets";

  CanFrame got;
  ASSERT_EQ(receive_next(receiver, got), ReceiveStatus::frame);
  const CandumpLogWriter writer = CandumpLogWriter::for_interface(iface).value();
  CandumpLogWriter::LineBuffer buffer{};
  // Both sockets received the same kernel buffer, hence the same time stamp.
  EXPECT_EQ(std::string(writer.format(got, buffer).value()), std::string(line));
  const auto parsed = parse_candump_log_line(line);
  ASSERT_TRUE(parsed.has_value()) << describe(parsed.error());
  const std::optional<CanFrame> parsed_frame = to_can_frame(*parsed);
  ASSERT_TRUE(parsed_frame.has_value()) << "candump logged a classical standard data frame";
  EXPECT_TRUE(carry_same_message(*parsed_frame, sent));
}

TEST(SocketCanBus, LoopbackOffHidesOurFramesFromOtherSockets) {
  const std::string iface = interface_name();
  SocketCanOptions quiet;
  quiet.loopback = false;
  OPEN_OR_FAIL(silent_sender, iface, IdFilter::none(), quiet);
  OPEN_OR_FAIL(sender, iface, IdFilter::none());
  OPEN_OR_FAIL(receiver, iface, only({0x6A7}));
  ASSERT_EQ(silent_sender.send(frame(0x6A7, {0x01})), SendStatus::ok);
  ASSERT_EQ(sender.send(frame(0x6A7, {0x02})), SendStatus::ok);
  CanFrame got;
  ASSERT_EQ(receive_next(receiver, got), ReceiveStatus::frame);
  EXPECT_EQ(got.data[0], 0x02) << "the frame of the socket without loopback must not appear";
  EXPECT_TRUE(drain(receiver).empty());
}

TEST(SocketCanBus, CountersFollowTheTraffic) {
  const std::string iface = interface_name();
  OPEN_OR_FAIL(sender, iface, IdFilter::none());
  OPEN_OR_FAIL(receiver, iface, only({0x6A8}));
  constexpr std::uint8_t kFrames = 25;
  for (std::uint8_t i = 0; i < kFrames; ++i) ASSERT_EQ(sender.send(frame(0x6A8, {i})), SendStatus::ok);
  CanFrame invalid = frame(0x6A8, {});
  invalid.dlc = 9;
  EXPECT_EQ(sender.send(invalid), SendStatus::invalid_frame);
  for (std::uint8_t i = 0; i < kFrames; ++i) {
    CanFrame got;
    ASSERT_EQ(receive_next(receiver, got), ReceiveStatus::frame);
    EXPECT_EQ(got.data[0], i) << "frames arrive in the order they were sent";
  }
  const BusHealth sent = sender.health();
  EXPECT_EQ(sent.frames_sent, kFrames);
  EXPECT_EQ(sent.tx_dropped, 1U) << "the invalid frame";
  const BusHealth received = receiver.health();
  EXPECT_EQ(received.frames_received, kFrames);
  EXPECT_EQ(received.rx_overflows, 0U);
  EXPECT_EQ(received.receive_errors, 0U);
}

TEST(SocketCanBus, FramesTheKernelDropsForAFullQueueAreCounted) {
  const std::string iface = interface_name();
  SocketCanOptions tiny_queue;
  tiny_queue.receive_buffer_bytes = 1;  // the kernel raises it to its minimum: a few frames
  OPEN_OR_FAIL(sender, iface, IdFilter::none());
  OPEN_OR_FAIL(receiver, iface, only({0x6A9}), tiny_queue);
  std::uint64_t accepted = 0;
  for (int i = 0; i < 300; ++i) accepted += sender.send(frame(0x6A9, {0x5A})) == SendStatus::ok ? 1U : 0U;
  std::uint64_t received = drain(receiver).size();
  // The kernel tells of drops with the next frame it queues after them.
  ASSERT_EQ(sender.send(frame(0x6A9, {0xA5})), SendStatus::ok);
  ++accepted;
  CanFrame last;
  ASSERT_EQ(receive_next(receiver, last), ReceiveStatus::frame);
  ++received;
  EXPECT_EQ(last.data[0], 0xA5);
  const BusHealth health = receiver.health();
  EXPECT_GT(health.rx_overflows, 0U) << "300 frames cannot fit a minimal receive buffer";
  EXPECT_EQ(received + health.rx_overflows, accepted) << "every frame is received or counted as lost";
  EXPECT_EQ(health.frames_received, received);
}

TEST(SocketCanBus, ErrorFramesAreCountedByClassAndBusOffStopsSending) {
  if (!bus_is_private()) GTEST_SKIP() << "fakes controller errors: needs the sandbox's private bus (VCAN_SANDBOX=uml)";
  const std::string iface = interface_name();
  OPEN_OR_FAIL(node, iface, only({0x6A6}));
  const auto take_error_frames = [&node] {
    CanFrame none;
    if (node.wait_readable(kReceiveTimeoutNs) != WaitStatus::readable) return ReceiveStatus::error;
    return node.receive(none);
  };
  // Error frames as a CAN driver reports them (linux/can/error.h): CAN_ERR_FLAG | class.
  ASSERT_EQ(run("cansend " + iface + " 20000040#0000000000000000"), 0);  // bus-off
  EXPECT_EQ(take_error_frames(), ReceiveStatus::empty) << "error frames are accounted, not handed out";
  BusHealth health = node.health();
  EXPECT_TRUE(health.bus_off);
  EXPECT_EQ(health.error_frames.bus_off, 1U);
  EXPECT_EQ(node.send(frame(0x6A6, {1})), SendStatus::bus_off);

  // Controller problem (TX error-passive) with error counters TX 128, RX 5.
  ASSERT_EQ(run("cansend " + iface + " 20000204#0020000000008005"), 0);
  EXPECT_EQ(take_error_frames(), ReceiveStatus::empty);
  // Lost arbitration and a protocol violation in one frame.
  ASSERT_EQ(run("cansend " + iface + " 2000000A#0000020000000000"), 0);
  EXPECT_EQ(take_error_frames(), ReceiveStatus::empty);
  ASSERT_EQ(run("cansend " + iface + " 20000100#0000000000000000"), 0);  // restarted
  EXPECT_EQ(take_error_frames(), ReceiveStatus::empty);

  health = node.health();
  EXPECT_FALSE(health.bus_off);
  EXPECT_FALSE(health.error_passive) << "a restart ends error-passive too";
  EXPECT_EQ(health.error_frames.total, 4U);
  EXPECT_EQ(health.error_frames.controller_problem, 1U);
  EXPECT_EQ(health.error_frames.error_passive, 1U);
  EXPECT_EQ(health.error_frames.lost_arbitration, 1U);
  EXPECT_EQ(health.error_frames.protocol_violation, 1U);
  EXPECT_EQ(health.error_frames.restarted, 1U);
  EXPECT_EQ(health.tx_error_counter, 128);
  EXPECT_EQ(health.rx_error_counter, 5);
  EXPECT_EQ(health.tx_dropped, 1U);
  EXPECT_EQ(node.send(frame(0x6A6, {2})), SendStatus::ok);
}

TEST(SocketCanBus, AnInterfaceThatIsDownIsReportedAtOpenAndOnSend) {
  if (!bus_is_private() || geteuid() != 0) {
    GTEST_SKIP() << "creates and takes down an interface: needs root on the sandbox's own kernel";
  }
  const std::string iface = "vcantest0";
  ASSERT_EQ(run("ip link add dev " + iface + " type vcan"), 0);
  const auto down = SocketCanBus::open(iface, IdFilter::all());
  ASSERT_FALSE(down.has_value());
  EXPECT_EQ(down.error().code, SocketCanOpenError::Code::interface_down) << down.error().message;
  EXPECT_NE(down.error().message.find("ip link set up vcantest0"), std::string::npos) << down.error().message;

  ASSERT_EQ(run("ip link set up " + iface), 0);
  OPEN_OR_FAIL(node, iface, IdFilter::all());
  ASSERT_EQ(node.send(frame(0x6AA, {1})), SendStatus::ok);
  ASSERT_EQ(run("ip link set down " + iface), 0);
  // The kernel reports the interface going down once, as a pending socket error (ENETDOWN),
  // to whichever call comes first; from then on every send finds the interface down.
  EXPECT_EQ(node.wait_readable(0), WaitStatus::readable) << "a pending socket error wakes a waiter";
  CanFrame none;
  EXPECT_EQ(node.receive(none), ReceiveStatus::error);
  EXPECT_EQ(node.send(frame(0x6AA, {2})), SendStatus::interface_down);
  const BusHealth health = node.health();
  EXPECT_EQ(health.receive_errors, 1U);
  EXPECT_EQ(health.last_os_error, ENETDOWN);
  EXPECT_EQ(health.tx_dropped, 1U);
  EXPECT_EQ(run("ip link del " + iface), 0);
}

TEST(SocketCanBus, SendReceiveWaitAndHealthAllocateNothing) {
  ASSERT_TRUE(hal::os::heap_allocations_counted()) << "link excavator_allocation_counter";
  const std::string iface = interface_name();
  OPEN_OR_FAIL(controller, iface, only({0x6AB}));
  OPEN_OR_FAIL(plant, iface, only({0x6AC}));
  const CanFrame command = frame(0x6AC, {1, 2, 3, 4, 5, 6, 7, 8});
  const CanFrame encoders = frame(0x6AB, {8, 7, 6, 5, 4, 3, 2, 1});
  std::uint64_t moved = 0;
  const std::uint64_t before = hal::os::heap_allocations();
  for (int tick = 0; tick < 200; ++tick) {
    moved += controller.send(command) == SendStatus::ok ? 1U : 0U;
    moved += plant.send(encoders) == SendStatus::ok ? 1U : 0U;
    CanFrame received;
    moved += plant.wait_readable(kReceiveTimeoutNs) == WaitStatus::readable ? 1U : 0U;
    while (plant.receive(received) == ReceiveStatus::frame) ++moved;
    moved += controller.wait_readable(kReceiveTimeoutNs) == WaitStatus::readable ? 1U : 0U;
    while (controller.receive(received) == ReceiveStatus::frame) ++moved;
    moved += controller.health().frames_received > 0 ? 1U : 0U;
  }
  const std::uint64_t after = hal::os::heap_allocations();
  EXPECT_EQ(after - before, 0U) << "heap allocations during 200 ticks over SocketCAN";
  EXPECT_EQ(moved, 200U * 7U) << "the loop really moved its frames";
}

TEST(SocketCanBus, AWaitTakesAWholeBurstInOneReceiveAndSetsItsTimeoutOnce) {
  // A lockstep answer: a burst of frames, then the next wait. The wait is the receive: the
  // frames are fetched by wait_readable() and handed out by receive() from the batch, and
  // SO_RCVTIMEO is set at the first wait only, while the timeout stays the same.
  const std::string iface = interface_name();
  OPEN_OR_FAIL(plant, iface, IdFilter::all());
  OPEN_OR_FAIL(controller, iface, only({0x6AD}));
  for (int sample = 0; sample < 3; ++sample) {
    std::vector<CanFrame> burst;
    for (std::uint8_t k = 0; k < 31; ++k) burst.push_back(frame(0x6AD, {static_cast<std::uint8_t>(sample), k}));
    ASSERT_EQ(plant.send_many(burst), burst.size());
    ASSERT_EQ(controller.wait_readable(kReceiveTimeoutNs), WaitStatus::readable) << "sample " << sample;
    std::vector<CanFrame> got;
    CanFrame f;
    // A frame delivered after the wait's receive stays queued for the next fetch; the loop
    // below takes them all, a wait's worth at a time.
    while (got.size() < burst.size()) {
      if (controller.receive(f) == ReceiveStatus::frame) {
        got.push_back(f);
      } else if (controller.wait_readable(kReceiveTimeoutNs) != WaitStatus::readable) {
        break;
      }
    }
    ASSERT_EQ(got.size(), burst.size()) << "sample " << sample;
    for (std::size_t k = 0; k < got.size(); ++k) EXPECT_TRUE(carry_same_message(got[k], burst[k])) << k;
    EXPECT_EQ(controller.receive(f), ReceiveStatus::empty);
  }
  EXPECT_EQ(controller.receive_timeout_changes(), 1U) << "one setsockopt for every wait with the same timeout";
  EXPECT_EQ(controller.health().frames_received, 93U);
}

TEST(SocketCanBus, AWaitWithNothingSentTimesOutAndAChangedTimeoutIsSetAgain) {
  OPEN_OR_FAIL(receiver, interface_name(), only({0x6AE}));
  EXPECT_EQ(receiver.wait_readable(20'000'000), WaitStatus::timeout);
  EXPECT_EQ(receiver.wait_readable(20'000'000), WaitStatus::timeout);
  EXPECT_EQ(receiver.receive_timeout_changes(), 1U);
  EXPECT_EQ(receiver.wait_readable(30'000'000), WaitStatus::timeout);
  EXPECT_EQ(receiver.receive_timeout_changes(), 2U);
  CanFrame none;
  EXPECT_EQ(receiver.receive(none), ReceiveStatus::empty);
  EXPECT_EQ(receiver.health(), BusHealth{}) << "a timeout is no error";
}

TEST(SocketCanBus, AnErrorFrameEndsAWaitAndIsAccountedNotHandedOut) {
  if (!bus_is_private()) GTEST_SKIP() << "fakes controller errors: needs the sandbox's private bus (VCAN_SANDBOX=uml)";
  const std::string iface = interface_name();
  OPEN_OR_FAIL(node, iface, only({0x6AE}));
  ASSERT_EQ(run("cansend " + iface + " 20000004#0004000000000000"), 0);  // controller problem: RX warning
  ASSERT_EQ(node.wait_readable(kReceiveTimeoutNs), WaitStatus::readable) << "the error frame was fetched";
  CanFrame none;
  EXPECT_EQ(node.receive(none), ReceiveStatus::empty) << "accounted, not handed out";
  EXPECT_EQ(node.health().error_frames.controller_problem, 1U);
  EXPECT_EQ(node.health().frames_received, 0U);
}

}  // namespace
}  // namespace hal::can
