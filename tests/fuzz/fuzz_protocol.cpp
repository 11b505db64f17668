// libFuzzer harness: every generated frame decoder (hal/excavator.dbc, and the codec-features
// DBC of tests/hal_protocol, which has the Motorola, 52-bit and [0|0] fields the real one
// lacks) behind its E2E receiver, fed random frames in random sequences.
//
// Input: a sequence of records, each
//   byte 0     message selector (index into the DBC's messages) and flags:
//              bit 7 set the length to the message's DLC, bit 6 fill in the right CRC
//              (so that the fuzzer gets past the CRC into the counter logic and the decoder)
//   byte 1     payload length 0..63 (more than 8 is a wrong length too)
//   byte 2     ticks since the previous record (the receivers' time)
//   then the payload bytes.
// Oracles, besides ASan/UBSan: each call's outcome is one of the documented ones; a payload
// of the wrong length is wrong_length and nothing else; a frame the receiver accepts has the
// DLC and the right CRC; a decoded in-range message packs without saturation, the packed
// frame decodes to the same values, and packing that again gives the same bytes; the E2E
// counters add up to the number of frames checked.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "codec_features_messages.hpp"
#include "hal/protocol/e2e_frame.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "hal/protocol/message_receiver.hpp"

namespace {

using hal::protocol::CodecStatus;
using hal::protocol::E2eStatus;

[[noreturn]] void fail(const char* message_name, const char* what) {
  std::fprintf(stderr, "fuzz_protocol: %s: %s\n", message_name, what);
  std::abort();
}

template <typename Message>
bool same_values(const Message& a, const Message& b) {
  for (std::size_t i = 0; i < Message::kSignalCount; ++i) {
    if (!(get_signal(a, i) == get_signal(b, i))) return false;
  }
  return true;
}

// The decoder alone, on any payload.
template <typename Message>
void check_decoder(std::span<const std::uint8_t> payload) {
  const char* name = Message::kName.data();
  const auto decoded = hal::protocol::unpack<Message>(payload);
  if (payload.size() != Message::kDlc) {
    if (decoded.result.status != CodecStatus::wrong_length) fail(name, "a payload of the wrong length decoded");
    return;
  }
  const CodecStatus status = decoded.result.status;
  if (status != CodecStatus::ok && status != CodecStatus::out_of_range) fail(name, "unpack gave a pack-only status");
  if ((status == CodecStatus::ok) != (decoded.result.signal_mask == 0)) fail(name, "status and signal mask disagree");
  if (status != CodecStatus::ok) return;

  const hal::protocol::PackedFrame packed = pack(decoded.msg, hal::protocol::e2e_counter(payload));
  if (!packed.result.ok()) fail(name, "an in-range decoded message does not pack cleanly");
  if (packed.id != Message::kId || packed.dlc != Message::kDlc) fail(name, "pack gave another ID or DLC");
  const auto again = hal::protocol::unpack<Message>(packed.payload());
  if (!again.ok() || !same_values(again.msg, decoded.msg)) fail(name, "pack/unpack does not round-trip");
  const hal::protocol::PackedFrame repacked = pack(again.msg, hal::protocol::e2e_counter(payload));
  if (repacked.data != packed.data) fail(name, "packing the same values twice gave different bytes");
  if (packed.data[hal::protocol::kE2eCrcByte] != hal::protocol::e2e_crc(Message::kE2eDataId, packed.payload())) {
    fail(name, "pack wrote a wrong CRC");
  }
}

// One receiver per message, as a node has; the counters are checked against an own tally.
template <typename Message>
struct Channel {
  hal::protocol::MessageReceiver<Message> receiver{3, 5};
  std::uint64_t checked = 0;

  void receive(std::span<const std::uint8_t> payload, std::uint64_t now) {
    const char* name = Message::kName.data();
    const auto received = receiver.receive(payload, now);
    ++checked;
    const bool accepted = hal::protocol::is_accepted(received.e2e);
    if (accepted && payload.size() != Message::kDlc) fail(name, "accepted a frame of the wrong length");
    if (accepted && payload[hal::protocol::kE2eCrcByte] != hal::protocol::e2e_crc(Message::kE2eDataId, payload)) {
      fail(name, "accepted a frame with a wrong CRC");
    }
    if (received.e2e == E2eStatus::wrong_length && payload.size() == Message::kDlc) {
      fail(name, "a frame of the right length was called wrong_length");
    }
    if (received.usable() && !received.codec.ok()) fail(name, "usable() despite a range fault");
    if (accepted &&
        (!receiver.e2e().synchronised() || receiver.e2e().last_counter() != hal::protocol::e2e_counter(payload))) {
      fail(name, "an accepted frame did not become the receiver's last counter");
    }
    if (!accepted && !received.codec.ok()) fail(name, "a rejected frame was decoded");
    const hal::protocol::E2eCounters& c = receiver.e2e_counters();
    const std::uint64_t total = std::uint64_t{c.accepted()} + c.rejected();
    if (total != checked) fail(name, "the E2E counters do not add up to the frames checked");
  }
};

template <typename Tuple>
struct Bus;

template <typename... Messages>
struct Bus<std::tuple<Messages...>> {
  std::tuple<Channel<Messages>...> channels;

  void deliver(std::size_t index, std::span<const std::uint8_t> payload, std::uint64_t now) {
    std::size_t i = 0;
    // Exactly one channel's index matches.
    (((i++ == index) ? (check_decoder<Messages>(payload), std::get<Channel<Messages>>(channels).receive(payload, now))
                     : void()),
     ...);
  }

  static constexpr std::size_t size() { return sizeof...(Messages); }
  static constexpr std::array<std::size_t, sizeof...(Messages)> dlcs{Messages::kDlc...};
  static constexpr std::array<std::uint16_t, sizeof...(Messages)> data_ids{Messages::kE2eDataId...};
};

template <typename Tuple>
void run_sequence(std::span<const std::uint8_t> input) {
  Bus<Tuple> bus;
  std::uint64_t now = 0;
  std::size_t at = 0;
  std::vector<std::uint8_t> payload;
  while (at + 3 <= input.size()) {
    const std::uint8_t selector = input[at];
    std::size_t length = input[at + 1] & 0x3FU;
    now += input[at + 2];
    at += 3;
    const std::size_t index = (selector & 0x3FU) % Bus<Tuple>::size();
    if ((selector & 0x80U) != 0) length = Bus<Tuple>::dlcs[index];
    const std::size_t available = std::min(length, input.size() - at);
    payload.assign(input.begin() + static_cast<std::ptrdiff_t>(at),
                   input.begin() + static_cast<std::ptrdiff_t>(at + available));
    payload.resize(length, 0);
    at += available;
    if ((selector & 0x40U) != 0 && !payload.empty()) {
      payload[hal::protocol::kE2eCrcByte] = hal::protocol::e2e_crc(Bus<Tuple>::data_ids[index], payload);
    }
    bus.deliver(index, payload, now);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  run_sequence<hal::protocol::MessageTypes>(input);
  run_sequence<hal_protocol_test::features::MessageTypes>(input);
  return 0;
}
