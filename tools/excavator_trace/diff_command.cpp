// excavator-trace diff: two logs compared per message stream, as golden-trace tests need them.
//
// Why per stream: two runs of the same lockstep dig give the same frames per identifier, but
// how the streams interleave depends on the processes' scheduling, and the timestamps on the
// host (or, stamped with the machine's time, on when the recorder started). What must be equal
// is each identifier's sequence of frames, bit for bit: E2E CRC and alive counter included.
#include <algorithm>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "tools/excavator_trace/frame_analysis.hpp"
#include "tools/excavator_trace/trace_commands.hpp"
#include "tools/excavator_trace/trace_text.hpp"

namespace excavator::trace {
namespace {

using hal::can::LoggedFrame;

struct StreamFrame {
  LoggedFrame frame;
  AnalysedFrame analysed;
  std::size_t line = 0;
};

/// The streams of one log, keyed like `stats` ("0x181", "0x100 remote"), in order of first
/// appearance.
struct Streams {
  std::map<std::string, std::vector<StreamFrame>> by_key;
  std::vector<std::string> order;
  std::size_t frames = 0;
};

Streams read_streams(TraceReader& reader, const IdSelection& ids) {
  Streams streams;
  FrameAnalyser analyser;
  LoggedFrame frame;
  while (reader.next(frame)) {
    if (!ids.selects(frame)) continue;
    const std::string key = statistics_key(frame);
    auto [at, inserted] = streams.by_key.try_emplace(key);
    if (inserted) streams.order.push_back(key);
    at->second.push_back({frame, analyser.analyse(frame), reader.line_number()});
    ++streams.frames;
  }
  return streams;
}

/// Everything of a frame that goes on the wire: kind, identifier, length, raw DLC, FD flags and
/// the data bytes (timestamp, interface and direction are the log's, not the bus's).
bool same_on_the_wire(const LoggedFrame& a, const LoggedFrame& b) {
  return a.type == b.type && a.extended == b.extended && a.id == b.id && a.length == b.length &&
         a.len8_dlc == b.len8_dlc && a.fd_flags == b.fd_flags && std::ranges::equal(a.payload(), b.payload());
}

struct Difference {
  std::string key;
  std::size_t index = 0;           // position in the stream
  const StreamFrame* a = nullptr;  // nullptr: A's stream ended
  const StreamFrame* b = nullptr;
  std::size_t a_count = 0, b_count = 0;

  /// When it happened, for choosing the earliest difference: A's time, else B's.
  [[nodiscard]] std::int64_t time_ns() const { return a != nullptr ? a->frame.timestamp_ns : b->frame.timestamp_ns; }
};

std::optional<Difference> first_difference(const std::string& key, const std::vector<StreamFrame>* a,
                                           const std::vector<StreamFrame>* b) {
  const std::size_t a_count = a != nullptr ? a->size() : 0;
  const std::size_t b_count = b != nullptr ? b->size() : 0;
  for (std::size_t i = 0; i < std::max(a_count, b_count); ++i) {
    const StreamFrame* fa = i < a_count ? &(*a)[i] : nullptr;
    const StreamFrame* fb = i < b_count ? &(*b)[i] : nullptr;
    if (fa == nullptr || fb == nullptr || !same_on_the_wire(fa->frame, fb->frame)) {
      return Difference{key, i, fa, fb, a_count, b_count};
    }
  }
  return std::nullopt;
}

std::string where(const StreamFrame* f, const std::string& source) {
  if (f == nullptr) return source + ": (the stream has ended)";
  return source + ":" + std::to_string(f->line) + " at " + seconds_text(f->frame.timestamp_ns) + " s";
}

/// One value of a frame for the signal table: the decoded signal, or the frame's text.
std::string value_text(const StreamFrame* f, std::size_t signal) {
  return f == nullptr ? std::string("-") : signal_value_text(f->analysed, signal);
}

void print_row(std::ostream& out, const std::string& name, const std::string& a, const std::string& b,
               bool header = false) {
  const bool differs = !header && a != b;
  out << (differs ? "* " : "  ") << name;
  out << std::string(name.size() < 26 ? 26 - name.size() : 1, ' ') << a;
  out << std::string(a.size() < 26 ? 26 - a.size() : 1, ' ') << b << '\n';
}

void print_difference(const Difference& d, const std::string& source_a, const std::string& source_b,
                      std::ostream& out) {
  const StreamFrame* any = d.a != nullptr ? d.a : d.b;
  const std::string label(message_label(any->frame, any->analysed));
  out << "first difference: " << d.key << " " << label << ", frame " << (d.index + 1) << " of the stream (" << d.a_count
      << " in A, " << d.b_count << " in B)\n";
  out << "  A " << where(d.a, source_a) << "\n  B " << where(d.b, source_b) << "\n";
  print_row(out, "", "A", "B", true);
  print_row(out, "frame", d.a != nullptr ? candump_frame_text(d.a->frame) : "-",
            d.b != nullptr ? candump_frame_text(d.b->frame) : "-");
  const AnalysedFrame& analysed = any->analysed;
  if (analysed.message == nullptr) return;
  const auto e2e = [](const StreamFrame* f) {
    if (f == nullptr || !f->analysed.e2e) return std::string("-");
    return verdict_text(*f->analysed.e2e) + ", counter " + std::to_string(f->analysed.e2e->counter);
  };
  const auto crc = [](const StreamFrame* f) {
    if (f == nullptr || f->frame.length == 0) return std::string("-");
    static constexpr char kHex[] = "0123456789ABCDEF";
    const std::uint8_t byte = f->frame.data[0];
    return std::string("0x") + kHex[byte >> 4U] + kHex[byte & 0x0FU];
  };
  print_row(out, "e2e", e2e(d.a), e2e(d.b));
  print_row(out, "crc", crc(d.a), crc(d.b));
  for (std::size_t i = 0; i < analysed.message->signals.size(); ++i) {
    print_row(out, std::string(analysed.message->signals[i].name), value_text(d.a, i), value_text(d.b, i));
  }
}

}  // namespace

bool write_diff(TraceReader& a, TraceReader& b, const IdSelection& ids, std::ostream& out) {
  const Streams streams_a = read_streams(a, ids);
  const Streams streams_b = read_streams(b, ids);
  std::vector<std::string> keys = streams_a.order;
  for (const std::string& key : streams_b.order) {
    if (!streams_a.by_key.contains(key)) keys.push_back(key);
  }
  std::vector<Difference> differences;
  for (const std::string& key : keys) {
    const auto in_a = streams_a.by_key.find(key);
    const auto in_b = streams_b.by_key.find(key);
    if (auto d = first_difference(key, in_a != streams_a.by_key.end() ? &in_a->second : nullptr,
                                  in_b != streams_b.by_key.end() ? &in_b->second : nullptr)) {
      differences.push_back(*d);
    }
  }
  if (differences.empty()) {
    out << "equal: " << streams_a.frames << " frames in " << keys.size() << " streams (A " << a.source() << ", B "
        << b.source() << ")\n";
    return true;
  }
  std::ranges::stable_sort(differences, {}, &Difference::time_ns);
  out << "different: " << differences.size() << " of " << keys.size() << " streams (A " << a.source() << ", "
      << streams_a.frames << " frames; B " << b.source() << ", " << streams_b.frames << " frames)\n";
  for (const Difference& d : differences) {
    out << "  " << d.key << ": from frame " << (d.index + 1) << " (A has " << d.a_count << ", B " << d.b_count << ")\n";
  }
  print_difference(differences.front(), a.source(), b.source(), out);
  return false;
}

}  // namespace excavator::trace
