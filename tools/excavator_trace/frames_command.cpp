// excavator-trace frames and log: the frames of a log, normalised for scripts, or rewritten
// as canonical candump lines.
#include <optional>
#include <stdexcept>
#include <string>

#include "hal/can/candump_log.hpp"
#include "tools/excavator_trace/trace_commands.hpp"
#include "tools/excavator_trace/trace_text.hpp"
#include "tools/excavator_trace/wire_bits.hpp"

namespace excavator::trace {

void write_frames_csv(TraceReader& reader, const IdSelection& ids, std::ostream& out) {
  out << "t_s,iface,id_hex,kind,flags,dlc,len,data_hex,direction,wire_bits\n";
  hal::can::LoggedFrame frame;
  while (reader.next(frame)) {
    if (!ids.selects(frame)) continue;
    const std::optional<unsigned> bits = exact_wire_bits(frame);
    const char* direction = frame.direction == hal::can::FrameDirection::received      ? "R"
                            : frame.direction == hal::can::FrameDirection::transmitted ? "T"
                                                                                       : "";
    out << seconds_text(frame.timestamp_ns) << ',' << frame.interface_name.view() << ",0x" << identifier_hex(frame)
        << ',' << hal::can::to_string(frame.type) << ',' << flags_text(frame) << ',' << dlc_field(frame) << ','
        << unsigned{frame.length} << ',' << data_hex(frame) << ',' << direction << ','
        << (bits ? std::to_string(*bits) : std::string()) << '\n';
  }
}

void write_canonical_line(const hal::can::LoggedFrame& frame, const TraceReader& reader, std::ostream& out) {
  hal::can::CandumpLineBuffer buffer{};
  // Cannot fail: the reader returns only frames the writer can write, and the buffer fits any.
  const auto line = hal::can::format_candump_log_line(frame, buffer);
  if (!line) {
    throw std::logic_error(reader.source() + ":" + std::to_string(reader.line_number()) +
                           ": the frame cannot be written back: " + std::string(hal::can::to_string(line.error())));
  }
  out << *line;
}

void write_canonical_log(TraceReader& reader, const IdSelection& ids, std::ostream& out) {
  hal::can::LoggedFrame frame;
  while (reader.next(frame)) {
    if (ids.selects(frame)) write_canonical_line(frame, reader, out);
  }
}

void write_cut(TraceReader& reader, const IdSelection& ids, const TimeWindow& window, std::ostream& out) {
  hal::can::LoggedFrame frame;
  bool have_first = false;
  std::int64_t first_ns = 0;
  while (reader.next(frame)) {
    if (!have_first) {
      have_first = true;
      first_ns = frame.timestamp_ns;
    }
    const std::int64_t since_first_ns = frame.timestamp_ns - first_ns;
    if (since_first_ns < window.from_ns || since_first_ns > window.to_ns) continue;
    if (ids.selects(frame)) write_canonical_line(frame, reader, out);
  }
}

}  // namespace excavator::trace
