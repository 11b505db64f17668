// excavator-trace replay: the recorded dig fed into one node in virtual time, and every frame
// the node sends compared with the recorded one per message stream, bit for bit.
//
// Why per stream, as `diff`: each identifier's sequence of frames is what the node determines;
// how its streams interleave with the peer's in the log is the recorder's (and, in real time,
// the scheduler's) doing.
#include "tools/excavator_trace/replay_command.hpp"

#include <algorithm>
#include <climits>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "firmware/config/config_file.hpp"
#include "firmware/program/json_writer.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/can/scripted_bus.hpp"
#include "hal/protocol/e2e_frame.hpp"
#include "tools/excavator_trace/frame_analysis.hpp"
#include "tools/excavator_trace/replay_clock.hpp"
#include "tools/excavator_trace/replay_nodes.hpp"
#include "tools/excavator_trace/trace_text.hpp"

namespace excavator::trace {

namespace {

using hal::can::CanFrame;
using hal::can::LoggedFrame;

/// In real time a tick is taken to have read the bus this long before the recorded time of the
/// frames it sent (its computation and the send's system call). The true time varies from tick
/// to tick and is not in the trace; of the values tried on the golden real-time trace (50 to
/// 850 µs) this one reproduces the most (docs/TRACES.md, "When the node sees a frame").
constexpr std::int64_t kRealtimeReadLeadNs = 50'000;

/// One position of a stream: the recorded frame, the replayed one, or both.
struct StreamPosition {
  const RecordedFrame* recorded = nullptr;
  const LoggedFrame* replayed = nullptr;
  std::size_t index = 0;
  [[nodiscard]] bool equal() const {
    return recorded != nullptr && replayed != nullptr && recorded->frame.id == replayed->id &&
           std::ranges::equal(recorded->frame.payload(), replayed->payload());
  }
};

struct StreamComparison {
  std::uint16_t id = 0;
  std::size_t recorded = 0;
  std::size_t replayed = 0;
  std::size_t mismatches = 0;
  std::optional<StreamPosition> first_mismatch;
};

std::string id_text(std::uint32_t id) {
  std::array<char, 8> text{};
  std::snprintf(text.data(), text.size(), "0x%03X", static_cast<unsigned>(id));
  return text.data();
}

/// The replayed frames, stamped with the time of the recorded frame at their place in their
/// stream (beyond the recorded stream: the virtual time, but not before the stream's last
/// recorded frame), in time order.
std::vector<LoggedFrame> replayed_frames(const ReplayScript& script, std::span<const CanFrame> sent,
                                         const hal::can::InterfaceName& iface) {
  std::vector<LoggedFrame> frames;
  std::map<std::uint16_t, std::size_t> index;
  for (const CanFrame& frame : sent) {
    LoggedFrame logged = hal::can::to_logged_frame(frame, iface);
    const auto stream = script.own_streams.find(frame.id);
    const std::size_t i = index[frame.id]++;
    if (stream != script.own_streams.end()) {
      const std::vector<RecordedFrame>& recorded = stream->second;
      logged.timestamp_ns = i < recorded.size() ? recorded[i].frame.timestamp_ns
                                                : std::max(frame.timestamp_ns, recorded.back().frame.timestamp_ns);
    }
    frames.push_back(logged);
  }
  std::ranges::stable_sort(frames, {}, &LoggedFrame::timestamp_ns);
  return frames;
}

std::vector<StreamComparison> compare(const ReplayScript& script, const std::vector<LoggedFrame>& replayed,
                                      std::map<std::uint16_t, std::vector<const LoggedFrame*>>& by_stream) {
  for (const LoggedFrame& frame : replayed) by_stream[static_cast<std::uint16_t>(frame.id)].push_back(&frame);
  std::vector<std::uint16_t> ids;
  for (const auto& [id, frames] : script.own_streams) ids.push_back(id);
  for (const auto& [id, frames] : by_stream) {
    if (!script.own_streams.contains(id)) ids.push_back(id);
  }
  std::ranges::sort(ids);
  std::vector<StreamComparison> result;
  for (const std::uint16_t id : ids) {
    StreamComparison c;
    c.id = id;
    const auto rec = script.own_streams.find(id);
    const std::vector<RecordedFrame>* recorded = rec != script.own_streams.end() ? &rec->second : nullptr;
    const std::vector<const LoggedFrame*>& mine = by_stream[id];
    c.recorded = recorded != nullptr ? recorded->size() : 0;
    c.replayed = mine.size();
    for (std::size_t i = 0; i < std::max(c.recorded, c.replayed); ++i) {
      StreamPosition p{i < c.recorded ? &(*recorded)[i] : nullptr, i < c.replayed ? mine[i] : nullptr, i};
      if (p.equal()) continue;
      ++c.mismatches;
      if (!c.first_mismatch) c.first_mismatch = p;
    }
    result.push_back(c);
  }
  return result;
}

/// The earliest first mismatch of all streams, by the recorded time (else the replayed).
const StreamComparison* earliest_mismatch(const std::vector<StreamComparison>& streams) {
  const StreamComparison* earliest = nullptr;
  std::int64_t earliest_ns = INT64_MAX;
  for (const StreamComparison& c : streams) {
    if (!c.first_mismatch) continue;
    const StreamPosition& p = *c.first_mismatch;
    const std::int64_t t = p.recorded != nullptr ? p.recorded->frame.timestamp_ns : p.replayed->timestamp_ns;
    if (t < earliest_ns) {
      earliest_ns = t;
      earliest = &c;
    }
  }
  return earliest;
}

/// The analysis of the frame at `index` of a stream, with that stream's E2E history.
template <typename FrameAt>
AnalysedFrame analysed_at(std::size_t index, FrameAt frame_at) {
  FrameAnalyser analyser;
  AnalysedFrame analysed;
  for (std::size_t i = 0; i <= index; ++i) analysed = analyser.analyse(frame_at(i));
  return analysed;
}

struct DecodedPosition {
  AnalysedFrame recorded, replayed;
  const MessageDescriptor* message = nullptr;
};

DecodedPosition decode(const ReplayScript& script, const std::map<std::uint16_t, std::vector<const LoggedFrame*>>& mine,
                       const StreamComparison& c) {
  const StreamPosition& p = *c.first_mismatch;
  DecodedPosition d;
  if (p.recorded != nullptr) {
    const std::vector<RecordedFrame>& stream = script.own_streams.at(c.id);
    d.recorded = analysed_at(p.index, [&](std::size_t i) -> const LoggedFrame& { return stream[i].frame; });
  }
  if (p.replayed != nullptr) {
    const std::vector<const LoggedFrame*>& stream = mine.at(c.id);
    d.replayed = analysed_at(p.index, [&](std::size_t i) -> const LoggedFrame& { return *stream[i]; });
  }
  d.message = d.recorded.message != nullptr ? d.recorded.message : d.replayed.message;
  return d;
}

void print_row(std::ostream& out, const std::string& name, const std::string& recorded, const std::string& replayed,
               bool header = false) {
  out << (!header && recorded != replayed ? "* " : "  ") << name;
  out << std::string(name.size() < 26 ? 26 - name.size() : 1, ' ') << recorded;
  out << std::string(recorded.size() < 26 ? 26 - recorded.size() : 1, ' ') << replayed << '\n';
}

std::string frame_text(const LoggedFrame* frame) { return frame != nullptr ? candump_frame_text(*frame) : "-"; }

std::string counter_text(const LoggedFrame* frame) {
  if (frame == nullptr || frame->length <= hal::protocol::kE2eCounterByte) return "-";
  return std::to_string(hal::protocol::e2e_counter(frame->payload()));
}

std::string crc_text(const LoggedFrame* frame) {
  if (frame == nullptr || frame->length == 0) return "-";
  std::array<char, 8> text{};
  std::snprintf(text.data(), text.size(), "0x%02X", static_cast<unsigned>(frame->data[hal::protocol::kE2eCrcByte]));
  return text.data();
}

void print_mismatch(std::ostream& out, const std::string& source, const StreamComparison& c, const DecodedPosition& d) {
  const StreamPosition& p = *c.first_mismatch;
  const LoggedFrame* recorded = p.recorded != nullptr ? &p.recorded->frame : nullptr;
  const std::int64_t t = recorded != nullptr ? recorded->timestamp_ns : p.replayed->timestamp_ns;
  out << "first difference: " << id_text(c.id) << " " << (d.message != nullptr ? d.message->name : "foreign")
      << ", frame " << (p.index + 1) << " of the stream (" << c.recorded << " recorded, " << c.replayed
      << " replayed), at " << seconds_text(t) << " s";
  if (p.recorded != nullptr) out << " (" << source << ":" << p.recorded->line << ")";
  if (p.replayed == nullptr) out << ": the node sent no such frame";
  if (p.recorded == nullptr) out << ": the recorded stream has ended";
  out << '\n';
  print_row(out, "", "recorded", "replayed", true);
  print_row(out, "frame", frame_text(recorded), frame_text(p.replayed));
  print_row(out, "alive_counter", counter_text(recorded), counter_text(p.replayed));
  print_row(out, "crc", crc_text(recorded), crc_text(p.replayed));
  if (d.message == nullptr) return;
  for (std::size_t i = 0; i < d.message->signals.size(); ++i) {
    print_row(out, std::string(d.message->signals[i].name),
              recorded != nullptr ? signal_value_text(d.recorded, i) : "-",
              p.replayed != nullptr ? signal_value_text(d.replayed, i) : "-");
  }
}

/// A signal's value for replay.json: the physical number, an enum's value name, or null.
void json_signal(program::JsonWriter& json, const AnalysedFrame& analysed, bool present, std::size_t i) {
  if (!present || !analysed.decoded) {
    json.null();
  } else if (!analysed.decoded->value_names[i].empty()) {
    json.string(analysed.decoded->value_names[i]);
  } else {
    json.number(analysed.decoded->physical[i]);
  }
}

void json_byte(program::JsonWriter& json, const LoggedFrame* frame, std::size_t byte, std::uint8_t mask) {
  if (frame == nullptr || frame->length <= byte) {
    json.null();
  } else {
    json.integer(static_cast<unsigned>(frame->data[byte] & mask));
  }
}

void write_json(const std::filesystem::path& file, const std::string& source, const ReplayOptions& options,
                const ReplayScript& script, std::size_t replayed, std::size_t unread, const std::string& account,
                const std::vector<StreamComparison>& streams, const StreamComparison* first,
                const DecodedPosition* decoded) {
  std::size_t compared = 0, mismatches = 0;
  for (const StreamComparison& c : streams) {
    compared += std::max(c.recorded, c.replayed);
    mismatches += c.mismatches;
  }
  program::JsonWriter json(2);
  json.begin_object();
  json.key("trace").string(source);
  json.key("node").string(to_string(options.node));
  json.key("mode").string(to_string(script.mode));
  json.key("machine_time").boolean(script.machine_time);
  json.key("scenario").string(config::to_string(options.scenario));
  json.key("frames_compared").integer(compared);
  json.key("mismatches").integer(mismatches);
  json.key("share_reproduced")
      .number(compared == 0 ? 0.0 : static_cast<double>(compared - mismatches) / static_cast<double>(compared));
  json.key("recorded_frames").integer(script.own_frames);
  json.key("replayed_frames").integer(replayed);
  json.key("fed_frames").integer(script.fed.size());
  json.key("fed_frames_not_read").integer(unread);
  json.key("third_party_frames").integer(script.third_party_frames);
  json.key("frames_before_node").integer(script.before_node_frames);
  json.key("not_replayable_frames").integer(script.not_replayable_frames);
  json.key("node_run").string(account);
  json.key("streams").begin_object();
  for (const StreamComparison& c : streams) {
    json.key(id_text(c.id)).begin_object();
    json.key("recorded").integer(c.recorded);
    json.key("replayed").integer(c.replayed);
    json.key("mismatches").integer(c.mismatches);
    json.end_object();
  }
  json.end_object();
  json.key("first_mismatch");
  if (first == nullptr) {
    json.null();
  } else {
    const StreamPosition& p = *first->first_mismatch;
    const LoggedFrame* recorded = p.recorded != nullptr ? &p.recorded->frame : nullptr;
    json.begin_object();
    json.key("t").number(static_cast<double>(recorded != nullptr ? recorded->timestamp_ns : p.replayed->timestamp_ns) *
                         1e-9);
    json.key("id").string(id_text(first->id));
    json.key("message").string(decoded->message != nullptr ? std::string(decoded->message->name) : "foreign");
    json.key("frame_in_stream").integer(p.index + 1);
    json.key("line");
    if (p.recorded != nullptr) {
      json.integer(p.recorded->line);
    } else {
      json.null();
    }
    json.key("recorded");
    recorded != nullptr ? json.string(candump_frame_text(*recorded)) : json.null();
    json.key("replayed");
    p.replayed != nullptr ? json.string(candump_frame_text(*p.replayed)) : json.null();
    json.key("signals").begin_object();
    json.key("alive_counter").begin_array();
    json_byte(json, recorded, hal::protocol::kE2eCounterByte, hal::protocol::kE2eCounterMask);
    json_byte(json, p.replayed, hal::protocol::kE2eCounterByte, hal::protocol::kE2eCounterMask);
    json.end_array();
    json.key("crc").begin_array();
    json_byte(json, recorded, hal::protocol::kE2eCrcByte, 0xFFU);
    json_byte(json, p.replayed, hal::protocol::kE2eCrcByte, 0xFFU);
    json.end_array();
    if (decoded->message != nullptr) {
      for (std::size_t i = 0; i < decoded->message->signals.size(); ++i) {
        json.key(decoded->message->signals[i].name).begin_array();
        json_signal(json, decoded->recorded, recorded != nullptr, i);
        json_signal(json, decoded->replayed, p.replayed != nullptr, i);
        json.end_array();
      }
    }
    json.end_object();
    json.end_object();
  }
  json.end_object();
  program::write_json_file(file, json);
}

void write_log(const std::filesystem::path& file, const std::vector<LoggedFrame>& frames) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  hal::can::CandumpLineBuffer buffer{};
  for (const LoggedFrame& frame : frames) {
    const auto line = hal::can::format_candump_log_line(frame, buffer);
    if (!line) throw std::runtime_error("cannot write a replayed frame: " + std::string(to_string(line.error())));
    out << *line;
  }
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

bool write_replay(TraceReader& reader, const ReplayOptions& options, std::ostream& out) {
  const ReplayScript script = read_replay_script(reader, options.node);
  config::DigConfiguration cfg = config::load_dig_configuration(options.config_file);
  if (options.reduced_model) cfg.controller.reduced_model = true;

  // Room for twice the recorded frames: a node that sends more is reported, not cut short.
  hal::can::ScriptedBus bus(node_filter(options.node), 2 * script.own_frames + 4096);
  const bool realtime = script.mode == TraceMode::realtime;
  const std::int64_t subinterval_ns = static_cast<std::int64_t>(std::llround(cfg.timing.subinterval_s * 1e9));
  // The controller's first frame goes out at its first tick, one subinterval after it starts;
  // the plant's at its start.
  const std::int64_t start_ns = realtime ? script.first_own_ns - kRealtimeReadLeadNs -
                                               (options.node == ReplayNode::controller ? subinterval_ns : 0)
                                         : script.first_own_ns;
  for (const FedFrame& fed : script.fed) {
    if (realtime) {
      bus.script(fed.frame, 0, fed.recorded_ns);
    } else {
      bus.script(fed.frame, fed.after_own_frames, INT64_MIN);
    }
  }
  ReplayClock clock(bus, realtime ? &script : nullptr, start_ns, kRealtimeReadLeadNs);
  const std::string account = options.node == ReplayNode::controller
                                  ? run_controller(cfg, options.scenario, script.mode, bus, clock)
                                  : run_plant(cfg, options.scenario, script.mode, bus, clock);

  const hal::can::InterfaceName iface = script.own_streams.begin()->second.front().frame.interface_name;
  const std::vector<LoggedFrame> replayed = replayed_frames(script, bus.sent_frames(), iface);
  std::map<std::uint16_t, std::vector<const LoggedFrame*>> by_stream;
  const std::vector<StreamComparison> streams = compare(script, replayed, by_stream);
  const StreamComparison* first = earliest_mismatch(streams);
  std::optional<DecodedPosition> decoded;
  if (first != nullptr) decoded = decode(script, by_stream, *first);

  const char* node = to_string(options.node);
  out << "replay into the " << node << ": " << to_string(script.mode)
      << (script.mode == TraceMode::lockstep ? (script.machine_time ? " (machine time)" : " (kernel time)") : "")
      << " trace " << reader.source() << ", " << script.own_frames << " frames of the " << node << " to compare, "
      << script.fed.size() << " fed";
  if (script.third_party_frames > 0) out << ", " << script.third_party_frames << " third-party frames left out";
  if (script.before_node_frames > 0) out << ", " << script.before_node_frames << " before the " << node << " started";
  if (script.not_replayable_frames > 0) out << ", " << script.not_replayable_frames << " not replayable";
  out << "\n" << node << ": " << account << "\n";
  std::size_t compared = 0, mismatches = 0;
  for (const StreamComparison& c : streams) {
    compared += std::max(c.recorded, c.replayed);
    mismatches += c.mismatches;
  }
  std::array<char, 32> share{};
  std::snprintf(
      share.data(), share.size(), "%.2f",
      compared == 0 ? 0.0 : 100.0 * static_cast<double>(compared - mismatches) / static_cast<double>(compared));
  out << (first == nullptr ? "equal: " : "different: ") << (compared - mismatches) << " of " << compared
      << " frames reproduced bit for bit (" << share.data() << " %):";
  for (const StreamComparison& c : streams) {
    out << " " << id_text(c.id) << " " << c.replayed << "/" << c.recorded;
    if (c.mismatches > 0) out << " (" << c.mismatches << " differ, from frame " << (c.first_mismatch->index + 1) << ")";
  }
  out << "\n";
  if (first != nullptr) print_mismatch(out, reader.source(), *first, *decoded);

  if (options.out_dir) {
    std::filesystem::create_directories(*options.out_dir);
    write_log(*options.out_dir / "replayed.log", replayed);
    write_json(*options.out_dir / "replay.json", reader.source(), options, script, bus.sent_frames().size(),
               bus.frames_left(), account, streams, first, decoded ? &*decoded : nullptr);
  }
  return first == nullptr;
}

}  // namespace excavator::trace
