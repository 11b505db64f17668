// excavator-trace stats: a log summed up per identifier, and the bus load it implies.
#include <array>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "firmware/program/json_writer.hpp"
#include "tools/excavator_trace/frame_analysis.hpp"
#include "tools/excavator_trace/trace_commands.hpp"
#include "tools/excavator_trace/trace_statistics.hpp"

namespace excavator::trace {
namespace {

using hal::protocol::E2eStatus;

constexpr std::array<E2eStatus, kE2eStatusCount> kStatuses{
    E2eStatus::ok,      E2eStatus::ok_some_lost, E2eStatus::initial, E2eStatus::repeated, E2eStatus::wrong_sequence,
    E2eStatus::bad_crc, E2eStatus::wrong_length};

TraceStatistics collect(TraceReader& reader, const IdSelection& ids) {
  TraceStatistics statistics;
  FrameAnalyser analyser;
  hal::can::LoggedFrame frame;
  while (reader.next(frame)) statistics.add(frame, analyser.analyse(frame), ids.selects(frame));
  return statistics;
}

std::string fixed(double value, int decimals) {
  std::array<char, 64> text{};
  std::snprintf(text.data(), text.size(), "%.*f", decimals, value);
  return text.data();
}

std::string milliseconds(const std::optional<double>& seconds) {
  return seconds ? fixed(*seconds * 1e3, 3) + " ms" : std::string("-");
}

std::string count_or_dash(const IdStatistics& row, std::uint64_t count) {
  return row.dbc != nullptr ? std::to_string(count) : std::string("-");
}

std::string cell(std::string_view text, std::size_t width, bool right = false) {
  std::string padding(text.size() < width ? width - text.size() : 0, ' ');
  return right ? padding + std::string(text) + " " : std::string(text) + padding + " ";
}

std::string outcomes_text(const IdStatistics& row) {
  if (row.dbc == nullptr) return "-";
  std::string text;
  for (const E2eStatus status : kStatuses) {
    const std::uint64_t count = row.e2e[static_cast<std::size_t>(status)];
    if (count == 0) continue;
    if (!text.empty()) text += ", ";
    text += std::string(hal::protocol::to_string(status)) + " " + std::to_string(count);
  }
  return text;
}

void write_text(const TraceStatistics& statistics, const std::string& source, std::ostream& out) {
  out << source << ": " << statistics.frames() << " frames over " << fixed(statistics.span_s(), 6) << " s\n";
  out << cell("id", 18) << cell("message", 17) << cell("kind", 6) << cell("frames", 8, true)
      << cell("mean period", 12, true) << cell("jitter", 11, true) << cell("DBC period", 11, true)
      << cell("counter gaps", 12, true) << cell("lost", 6, true) << cell("CRC failures", 12, true)
      << cell("out of range", 12, true) << "E2E outcomes\n";
  for (const IdStatistics* row : statistics.rows()) {
    out << cell(row->key, 18) << cell(row->message, 17) << cell(hal::can::to_string(row->type), 6)
        << cell(std::to_string(row->frames), 8, true) << cell(milliseconds(row->mean_period_s()), 12, true)
        << cell(milliseconds(row->jitter_s()), 11, true) << cell(milliseconds(row->dbc_period_s()), 11, true)
        << cell(count_or_dash(*row, row->counter_gaps), 12, true)
        << cell(count_or_dash(*row, row->lost_frames), 6, true)
        << cell(count_or_dash(*row, row->crc_failures()), 12, true)
        << cell(count_or_dash(*row, row->out_of_range), 12, true) << outcomes_text(*row) << '\n';
  }
  const std::optional<double> load = statistics.bus_load();
  if (!load) {
    out << "bus load: the log spans no time\n";
  } else {
    out << "bus load at " << dbc_bit_rate_bit_per_s() << " bit/s over " << fixed(statistics.span_s(), 6)
        << " s: " << fixed(*load * 100.0, 2) << " % with the frames' actual stuff bits, "
        << fixed(statistics.bus_load_worst_case().value_or(0.0) * 100.0, 2) << " % with worst-case stuffing\n";
    for (const IdStatistics* row : statistics.rows()) {
      const std::optional<double> row_load = statistics.bus_load(*row);
      if (!row_load) continue;
      out << "  " << cell(row->key, 18) << cell(row->message, 17)
          << cell(fixed(static_cast<double>(row->frames) / statistics.span_s(), 1), 10, true) << "frames/s "
          << cell(fixed(*row_load * 100.0, 2), 6, true) << "%\n";
    }
  }
  if (statistics.frames_not_in_bus_load() > 0) {
    out << "  not in the load: " << statistics.frames_not_in_bus_load()
        << " error and CAN FD frames (no classical bit count)\n";
  }
}

std::string json_optional(const std::optional<double>& value) {
  return value ? program::json_number(*value) : std::string("null");
}

/// A JSON string of text that holds no quote, backslash or control character (keys and DBC
/// names), escaped all the same.
std::string json_string(std::string_view text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (static_cast<unsigned char>(c) < 0x20U) {
      std::array<char, 8> escaped{};
      std::snprintf(escaped.data(), escaped.size(), "\\u%04x", static_cast<unsigned>(c));
      quoted += escaped.data();
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

std::string json_count(const IdStatistics& row, std::uint64_t count) {
  return row.dbc != nullptr ? std::to_string(count) : std::string("null");
}

void write_json(const TraceStatistics& statistics, std::ostream& out) {
  out << "{\n";
  out << "  \"frames\": " << statistics.frames() << ",\n";
  out << "  \"span_s\": " << program::json_number(statistics.span_s()) << ",\n";
  out << "  \"bit_rate_bit_per_s\": " << dbc_bit_rate_bit_per_s() << ",\n";
  out << "  \"bus_load\": " << json_optional(statistics.bus_load()) << ",\n";
  out << "  \"bus_load_worst_case\": " << json_optional(statistics.bus_load_worst_case()) << ",\n";
  out << "  \"frames_not_in_bus_load\": " << statistics.frames_not_in_bus_load() << ",\n";
  out << "  \"by_id\": {";
  const auto rows = statistics.rows();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const IdStatistics& row = *rows[i];
    out << (i == 0 ? "\n" : ",\n") << "    " << json_string(row.key) << ": {\n";
    out << "      \"message\": " << json_string(row.message) << ",\n";
    out << "      \"kind\": " << json_string(hal::can::to_string(row.type)) << ",\n";
    out << "      \"frames\": " << row.frames << ",\n";
    out << "      \"mean_period_s\": " << json_optional(row.mean_period_s()) << ",\n";
    out << "      \"jitter_s\": " << json_optional(row.jitter_s()) << ",\n";
    out << "      \"dbc_period_s\": " << json_optional(row.dbc_period_s()) << ",\n";
    out << "      \"counter_gaps\": " << json_count(row, row.counter_gaps) << ",\n";
    out << "      \"lost_frames\": " << json_count(row, row.lost_frames) << ",\n";
    out << "      \"crc_failures\": " << json_count(row, row.crc_failures()) << ",\n";
    out << "      \"out_of_range\": " << json_count(row, row.out_of_range) << ",\n";
    out << "      \"e2e\": ";
    if (row.dbc == nullptr) {
      out << "null";
    } else {
      out << "{";
      for (std::size_t s = 0; s < kStatuses.size(); ++s) {
        out << (s == 0 ? "" : ", ") << json_string(hal::protocol::to_string(kStatuses[s])) << ": "
            << row.e2e[static_cast<std::size_t>(kStatuses[s])];
      }
      out << "}";
    }
    out << ",\n";
    out << "      \"wire_bits\": " << (row.bits_counted ? std::to_string(row.wire_bits) : std::string("null")) << ",\n";
    out << "      \"worst_case_wire_bits\": "
        << (row.bits_counted ? std::to_string(row.worst_case_wire_bits) : std::string("null")) << ",\n";
    out << "      \"bus_load\": " << json_optional(statistics.bus_load(row)) << "\n";
    out << "    }";
  }
  out << (rows.empty() ? "}\n" : "\n  }\n");
  out << "}\n";
}

}  // namespace

void write_statistics(TraceReader& reader, const IdSelection& ids, bool json, std::ostream& out) {
  const TraceStatistics statistics = collect(reader, ids);
  if (json) {
    write_json(statistics, out);
  } else {
    write_text(statistics, reader.source(), out);
  }
}

}  // namespace excavator::trace
