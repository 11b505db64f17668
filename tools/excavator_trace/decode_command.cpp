// excavator-trace decode: the frames of a log with the meaning the DBC gives them.
#include <algorithm>
#include <string>
#include <string_view>

#include "hal/can/logged_frame.hpp"
#include "tools/excavator_trace/frame_analysis.hpp"
#include "tools/excavator_trace/trace_commands.hpp"
#include "tools/excavator_trace/trace_text.hpp"

namespace excavator::trace {
namespace {

using hal::can::LoggedFrame;
using hal::can::LoggedFrameType;

constexpr std::size_t kTimeWidth = 18;  // "1700000000.000000" and a space
constexpr std::size_t kIdWidth = 9;     // 8 digits and a space
constexpr std::size_t kCounterWidth = 4;
constexpr std::size_t kVerdictWidth = 24;  // "wrong_sequence(lost=14)" and a space

std::string padded(std::string_view text, std::size_t width) {
  std::string cell(text);
  if (cell.size() < width) cell.append(width - cell.size(), ' ');
  return cell;
}

std::size_t message_width() {
  std::size_t width = std::string_view("message").size();
  for (const MessageDescriptor& message : dbc_messages()) width = std::max(width, message.name.size());
  return width + 1;
}

std::string signals_text(const AnalysedFrame& analysed, const LoggedFrame& frame) {
  const MessageDescriptor& message = *analysed.message;
  if (!analysed.decoded) {
    return std::to_string(frame.length) + " bytes, the DBC's DLC is " + std::to_string(message.dlc) + ": not decoded";
  }
  const DecodedPayload& decoded = *analysed.decoded;
  std::string text;
  for (std::size_t i = 0; i < message.signals.size(); ++i) {
    const hal::protocol::SignalInfo& signal = message.signals[i];
    if (!text.empty()) text += ", ";
    text += signal.name;
    text += '=';
    if (!decoded.value_names[i].empty()) {
      text += decoded.value_names[i];
      text += '(';
      text += physical_text(signal, decoded.physical[i]);
      text += ')';
    } else {
      text += physical_text(signal, decoded.physical[i]);
      if (!signal.unit.empty()) {
        text += ' ';
        text += signal.unit;
      }
    }
    if ((decoded.result.signal_mask >> i & 1U) != 0U) text += " !out_of_range";
  }
  return text;
}

/// What a frame that is no DBC message carries, by its kind: "data DEADBEEF", "ext data …",
/// "remote request, length 4", "fd brs data AABB", "error frame: bus-error; data 00…".
std::string foreign_text(const LoggedFrame& frame) {
  std::string data = data_hex(frame);
  if (data.empty()) data = "(none)";
  const std::string flags = flags_text(frame);
  std::string text;
  switch (frame.type) {
    case LoggedFrameType::data:
      if (!flags.empty()) text.append(flags).append(" ");
      text.append("data ").append(data);
      break;
    case LoggedFrameType::remote:
      if (!flags.empty()) text.append(flags).append(" ");
      text.append("remote request, length ").append(std::to_string(frame.length));
      break;
    case LoggedFrameType::fd:
      text.append("fd ");
      if (!flags.empty()) text.append(flags).append(" ");
      text.append("data ").append(data);
      break;
    case LoggedFrameType::error:
      text.append("error frame: ").append(error_classes_text(frame.id)).append("; data ").append(data);
      break;
  }
  if (frame.len8_dlc != 0U) text.append(", raw DLC ").append(std::to_string(frame.len8_dlc));
  return text;
}

}  // namespace

void write_decode_table(TraceReader& reader, const IdSelection& ids, std::ostream& out) {
  const std::size_t name_width = message_width();
  out << padded("t_s", kTimeWidth) << padded("iface", 7) << padded("id", kIdWidth) << padded("message", name_width)
      << padded("ctr", kCounterWidth) << padded("e2e", kVerdictWidth) << "signals\n";
  FrameAnalyser analyser;
  LoggedFrame frame;
  while (reader.next(frame)) {
    const AnalysedFrame analysed = analyser.analyse(frame);
    if (!ids.selects(frame)) continue;
    std::string row = padded(seconds_text(frame.timestamp_ns), kTimeWidth) + padded(frame.interface_name.view(), 7) +
                      padded(identifier_hex(frame), kIdWidth) + padded(message_label(frame, analysed), name_width);
    if (analysed.message != nullptr) {
      row += padded(frame.length >= 2 ? std::to_string(analysed.e2e->counter) : std::string("-"), kCounterWidth) +
             padded(verdict_text(*analysed.e2e), kVerdictWidth) + signals_text(analysed, frame);
    } else {
      row += padded("-", kCounterWidth) + padded("-", kVerdictWidth) + foreign_text(frame);
    }
    out << row << '\n';
  }
}

void write_decode_csv(TraceReader& reader, const IdSelection& ids, const SignalSelection& signals, std::ostream& out) {
  out << "t,id,message,signal,value,unit\n";
  FrameAnalyser analyser;
  LoggedFrame frame;
  while (reader.next(frame)) {
    const AnalysedFrame analysed = analyser.analyse(frame);
    if (!ids.selects(frame)) continue;
    if (!signals.selects_all() && (analysed.message == nullptr || !signals.selects_any_of(*analysed.message))) continue;
    const std::string head = seconds_text(frame.timestamp_ns) + ",0x" + identifier_hex(frame) + "," +
                             std::string(message_label(frame, analysed)) + ",";
    if (analysed.message == nullptr) {
      out << head << "frame," << candump_frame_text(frame) << ",\n";
      continue;
    }
    out << head << "e2e," << hal::protocol::to_string(analysed.e2e->status) << ",\n";
    if (!analysed.decoded) continue;
    for (std::size_t i = 0; i < analysed.message->signals.size(); ++i) {
      if (!signals.selects(*analysed.message, i)) continue;
      const hal::protocol::SignalInfo& signal = analysed.message->signals[i];
      out << head << signal.name << ',' << physical_text(signal, analysed.decoded->physical[i]) << ',' << signal.unit
          << '\n';
    }
  }
}

}  // namespace excavator::trace
