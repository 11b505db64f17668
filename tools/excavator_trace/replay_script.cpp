#include "tools/excavator_trace/replay_script.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <set>
#include <utility>

#include "hal/protocol/e2e_frame.hpp"
#include "hal/protocol/excavator_messages.hpp"
#include "tools/excavator_trace/message_catalogue.hpp"

namespace excavator::trace {

namespace {

namespace protocol = hal::protocol;

template <typename... Messages>
std::vector<std::uint16_t> identifiers_sent_by(std::string_view sender) {
  std::vector<std::uint16_t> ids;
  ((Messages::kSender == sender ? ids.push_back(static_cast<std::uint16_t>(Messages::kId)) : void()), ...);
  std::ranges::sort(ids);
  return ids;
}

// Every message of the DBC, so that a message added there is sorted by its sender here.
const std::vector<std::uint16_t>& controller_ids() {
  static const std::vector<std::uint16_t> ids =
      identifiers_sent_by<protocol::Sync, protocol::CylinderCommand, protocol::EncoderBoomArm, protocol::EncoderBucket,
                          protocol::BucketForce, protocol::ControllerStatus, protocol::PlantStatus>("CONTROLLER");
  return ids;
}
const std::vector<std::uint16_t>& plant_ids() {
  static const std::vector<std::uint16_t> ids =
      identifiers_sent_by<protocol::Sync, protocol::CylinderCommand, protocol::EncoderBoomArm, protocol::EncoderBucket,
                          protocol::BucketForce, protocol::ControllerStatus, protocol::PlantStatus>("PLANT");
  return ids;
}

bool contains(const std::vector<std::uint16_t>& ids, std::uint32_t id) {
  return std::ranges::binary_search(ids, static_cast<std::uint16_t>(id));
}

/// Which frames of the streams `ids` a third node put on the bus (true), in log order. A
/// node's own frame has the message's length and E2E CRC, and its alive counter is the one
/// after the node's previous frame of the stream. A 4-bit counter cannot tell an old frame
/// replayed by a third node from the node's next one when the counters happen to agree, but
/// the node's real next frame then follows with the same counter: a frame that is a byte-exact
/// copy of an earlier frame of its stream, followed by another frame with its counter (and
/// other bytes) before the counter moves on, is the copy.
std::vector<bool> third_party_flags(const std::vector<RecordedFrame>& frames, const std::vector<std::uint16_t>& ids) {
  std::vector<bool> flags(frames.size(), false);
  std::map<std::uint32_t, std::vector<std::size_t>> streams;  // candidates: right length and CRC
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const hal::can::LoggedFrame& frame = frames[i].frame;
    if (!hal::can::to_can_frame(frame) || !contains(ids, frame.id)) continue;
    const MessageDescriptor* message = find_message(frame);
    const auto payload = frame.payload();
    if (message == nullptr || payload.size() != message->dlc || payload.size() < protocol::kE2eMinimumDlc ||
        protocol::e2e_crc(message->e2e_data_id, payload) != payload[protocol::kE2eCrcByte]) {
      flags[i] = true;
      continue;
    }
    streams[frame.id].push_back(i);
  }
  const auto bytes = [&](std::size_t i) {
    const auto payload = frames[i].frame.payload();
    return std::vector<std::uint8_t>(payload.begin(), payload.end());
  };
  const auto counter = [&](std::size_t i) { return protocol::e2e_counter(frames[i].frame.payload()); };
  for (const auto& [id, candidates] : streams) {
    std::optional<std::uint8_t> last;
    std::set<std::vector<std::uint8_t>> accepted;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const std::size_t i = candidates[k];
      const std::uint8_t c = counter(i);
      if (last && c != protocol::e2e_next_counter(*last)) {
        flags[i] = true;
        continue;
      }
      const std::vector<std::uint8_t> mine = bytes(i);
      if (last && accepted.contains(mine)) {
        for (std::size_t q = k + 1; q < candidates.size(); ++q) {
          const std::uint8_t cq = counter(candidates[q]);
          if (cq == protocol::e2e_next_counter(c)) break;
          if (cq == c && bytes(candidates[q]) != mine) {
            flags[i] = true;
            break;
          }
        }
        if (flags[i]) continue;
      }
      accepted.insert(mine);
      last = c;
    }
  }
  return flags;
}

/// True when the SYNCs are stamped with the machine's time (excavator-bus-recorder --time
/// machine): every SYNC with a tick above 0 at the first one's time plus its tick difference
/// times one common subinterval. Kernel times bunch a sample period's SYNCs together instead.
bool machine_time(const std::vector<RecordedFrame>& frames) {
  std::optional<std::pair<std::uint32_t, std::int64_t>> first;
  std::int64_t subinterval_ns = 0;
  bool any = false;
  for (const RecordedFrame& f : frames) {
    if (f.frame.id != protocol::Sync::kId || !hal::can::to_can_frame(f.frame) ||
        f.frame.length != protocol::Sync::kDlc) {
      continue;
    }
    const std::uint32_t tick = protocol::unpack<protocol::Sync>(f.frame.payload()).msg.tick;
    if (tick == 0) continue;
    if (!first) {
      first = std::pair{tick, f.frame.timestamp_ns};
      continue;
    }
    if (tick <= first->first) return false;
    const std::int64_t ticks = static_cast<std::int64_t>(tick - first->first);
    const std::int64_t elapsed_ns = f.frame.timestamp_ns - first->second;
    if (subinterval_ns == 0) subinterval_ns = elapsed_ns / ticks;
    if (subinterval_ns <= 0 || elapsed_ns != subinterval_ns * ticks) return false;
    any = true;
  }
  return any;
}

std::uint32_t sync_tick(const hal::can::LoggedFrame& frame) {
  return protocol::unpack<protocol::Sync>(frame.payload()).msg.tick;
}

}  // namespace

const char* to_string(ReplayNode node) noexcept { return node == ReplayNode::controller ? "controller" : "plant"; }
const char* to_string(TraceMode mode) noexcept { return mode == TraceMode::lockstep ? "lockstep" : "realtime"; }

const std::vector<std::uint16_t>& own_identifiers(ReplayNode node) {
  return node == ReplayNode::controller ? controller_ids() : plant_ids();
}

ReplayScript read_replay_script(TraceReader& reader, ReplayNode node) {
  const std::vector<std::uint16_t>& own = own_identifiers(node);
  const std::vector<std::uint16_t>& peer =
      own_identifiers(node == ReplayNode::controller ? ReplayNode::plant : ReplayNode::controller);
  // The whole log first: a malformed line anywhere stops the replay before it starts.
  std::vector<RecordedFrame> frames;
  hal::can::LoggedFrame frame;
  while (reader.next(frame)) frames.push_back({frame, reader.line_number()});

  ReplayScript script;
  bool any_sync = false, any_command = false, any_peer = false;
  for (const RecordedFrame& f : frames) {
    if (!hal::can::to_can_frame(f.frame)) continue;
    any_sync = any_sync || f.frame.id == protocol::Sync::kId;
    any_command = any_command || f.frame.id == protocol::CylinderCommand::kId;
    any_peer = any_peer || contains(peer, f.frame.id);
  }
  if (!any_sync && !any_command) {
    throw TraceInputError(reader.source() +
                          ": cannot tell the mode: no SYNC frame (0x080, lockstep) and no CylinderCommand "
                          "(0x100, real time)");
  }
  script.mode = any_sync ? TraceMode::lockstep : TraceMode::realtime;
  if (!any_peer) {
    throw TraceInputError(reader.source() + ": no frame of the " +
                          to_string(node == ReplayNode::controller ? ReplayNode::plant : ReplayNode::controller) +
                          " to feed the " + to_string(node) + " with");
  }

  const std::vector<bool> own_third_party = third_party_flags(frames, own);
  const std::vector<bool> peer_third_party = third_party_flags(frames, peer);
  script.machine_time = script.mode == TraceMode::lockstep && machine_time(frames);
  std::uint64_t own_before = 0;       // genuine own frames so far
  std::uint64_t command_release = 0;  // own frames before the latest genuine command
  constexpr std::size_t kNoBurst = SIZE_MAX;
  std::size_t burst_end = kNoBurst;  // where the next SYNC of the command's burst goes
  bool started = false;
  for (std::size_t index = 0; index < frames.size(); ++index) {
    const RecordedFrame& f = frames[index];
    const std::optional<hal::can::CanFrame> can = hal::can::to_can_frame(f.frame);
    if (!can) {
      ++script.not_replayable_frames;
      continue;
    }
    if (contains(own, can->id)) {
      if (own_third_party[index]) {
        ++script.third_party_frames;
        continue;
      }
      if (!started) script.first_own_ns = f.frame.timestamp_ns;
      started = true;
      script.own_streams[can->id].push_back(f);
      ++script.own_frames;
      ++own_before;
      continue;
    }
    if (!started) {
      ++script.before_node_frames;
      continue;
    }
    FedFrame fed{*can, own_before, f.frame.timestamp_ns};
    if (can->id == protocol::CylinderCommand::kId && !peer_third_party[index]) {
      command_release = own_before;
      burst_end = kNoBurst;
    }
    const bool burst_sync =
        script.machine_time && can->id == protocol::Sync::kId && sync_tick(f.frame) > 0 && command_release > 0;
    if (!burst_sync) {
      script.fed.push_back(fed);
      continue;
    }
    // A sample period's SYNCs went out in one bus call with the command before them: they are
    // released with it, and fed before what the log holds between them (the recorder sorted
    // each SYNC into the subinterval it asks for, after the answers to the SYNCs before it).
    fed.after_own_frames = command_release;
    if (burst_end == kNoBurst) {
      script.fed.push_back(fed);
      burst_end = script.fed.size();
    } else {
      script.fed.insert(script.fed.begin() + static_cast<std::ptrdiff_t>(burst_end), fed);
      ++burst_end;
    }
  }
  if (script.own_frames == 0) {
    throw TraceInputError(reader.source() + ": no frame of the " + to_string(node) + " to compare with");
  }
  return script;
}

}  // namespace excavator::trace
