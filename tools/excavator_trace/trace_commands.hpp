#pragma once
/// The subcommands of excavator-trace, each reading
/// one log through a TraceReader and writing its output to a stream. Every one of them throws
/// TraceInputError (from the reader) at the first malformed line; what it wrote before stays.
#include <climits>
#include <cstdint>
#include <ostream>

#include "tools/excavator_trace/id_selection.hpp"
#include "tools/excavator_trace/signal_selection.hpp"
#include "tools/excavator_trace/trace_reader.hpp"

namespace excavator::trace {

/// `decode`: one table row per frame: time, interface, identifier, message, alive counter,
/// E2E verdict, and the signals in physical units ("!out_of_range" marks a value beyond its
/// DBC limits); frames that are no DBC message are described by their kind.
void write_decode_table(TraceReader& reader, const IdSelection& ids, std::ostream& out);

/// `decode --csv`: long form "t,id,message,signal,value,unit": per DBC frame a row `e2e` with
/// the verdict, then one row per signal; per other frame one row `frame` with its candump text.
/// With a selection of `signals` (--signal), only the frames of messages that have one of them,
/// each with its `e2e` row and the rows of the selected signals; no other frame.
void write_decode_csv(TraceReader& reader, const IdSelection& ids, const SignalSelection& signals, std::ostream& out);

/// `frames`: "t_s,iface,id_hex,kind,flags,dlc,len,data_hex,direction,wire_bits", one row per frame.
void write_frames_csv(TraceReader& reader, const IdSelection& ids, std::ostream& out);

/// `log`: the frames again as candump's canonical log lines (hal/can/candump_log's writer).
void write_canonical_log(TraceReader& reader, const IdSelection& ids, std::ostream& out);

/// One line of canonical candump text for `frame`, read at the reader's current line.
void write_canonical_line(const hal::can::LoggedFrame& frame, const TraceReader& reader, std::ostream& out);
/// Which part of a log `cut` keeps: from_ns ≤ t − t(first frame) ≤ to_ns.
struct TimeWindow {
  std::int64_t from_ns = 0;
  std::int64_t to_ns = INT64_MAX;
};
/// `cut`: the frames of `window` (and of `ids`) as canonical candump lines, timestamps kept.
void write_cut(TraceReader& reader, const IdSelection& ids, const TimeWindow& window, std::ostream& out);
/// `diff`: compares two logs per message stream (each identifier and kind's sequence of
/// frames: kind, identifier, length, flags and data bytes, E2E CRC and counter included;
/// timestamps and the interleaving of streams are not compared). Writes "equal …" and returns
/// true, or writes the first difference, decoded signal by signal with both times, and
/// returns false.
[[nodiscard]] bool write_diff(TraceReader& a, TraceReader& b, const IdSelection& ids, std::ostream& out);
/// `stats`: per identifier and in total, as text or (`json`) as a JSON object.
void write_statistics(TraceReader& reader, const IdSelection& ids, bool json, std::ostream& out);

}  // namespace excavator::trace
