// The protocol library allocates nothing: pack, unpack, the E2E CRC and the receivers run in
// the 1 ms loop, where the firmware must not touch the heap after initialisation.
#include <cstdint>
#include <gtest/gtest.h>
#include <tuple>

#include "hal/os/allocation_counter.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "hal/protocol/message_receiver.hpp"

namespace {

template <typename Message>
std::uint32_t exercise(std::uint64_t ticks) {
  hal::protocol::MessageReceiver<Message> receiver(1, 3);
  std::uint8_t counter = 0;
  std::uint32_t usable = 0;
  for (std::uint64_t tick = 0; tick < ticks; ++tick) {
    Message msg{};
    for (std::size_t i = 0; i < Message::kSignalCount; ++i) {
      (void)set_signal(msg, i, Message::kSignals[i].minimum);
    }
    const hal::protocol::PackedFrame packed = pack(msg, counter);
    counter = hal::protocol::e2e_next_counter(counter);
    const auto decoded = hal::protocol::unpack<Message>(packed.payload());
    const auto received = receiver.receive(packed.payload(), tick);
    usable += (received.usable() && decoded.ok()) ? 1U : 0U;
    (void)receiver.timed_out(tick);
  }
  return usable;
}

TEST(ProtocolAllocations, PackUnpackAndReceiveAllocateNothing) {
  ASSERT_TRUE(hal::os::heap_allocations_counted()) << "allocation counter not linked in";
  constexpr std::uint64_t kTicks = 2000;
  const std::uint64_t before = hal::os::heap_allocations();
  const std::uint32_t usable = std::apply([](auto... message) { return (exercise<decltype(message)>(kTicks) + ...); },
                                          hal::protocol::MessageTypes{});
  const std::uint64_t after = hal::os::heap_allocations();
  EXPECT_EQ(after - before, 0U) << "heap allocations in the protocol's hot path";
  EXPECT_EQ(usable, kTicks * std::tuple_size_v<hal::protocol::MessageTypes>)
      << "every frame must have gone the whole way (else the loop proved little)";
}

}  // namespace
