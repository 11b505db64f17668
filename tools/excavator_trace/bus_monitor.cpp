#include "tools/excavator_trace/bus_monitor.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string_view>

#include "hal/protocol/e2e_receiver.hpp"
#include "tools/excavator_trace/trace_text.hpp"

namespace excavator::trace {
namespace {

using hal::can::LoggedFrame;
using hal::can::LoggedFrameType;
using hal::protocol::E2eStatus;

constexpr std::size_t kIdWidth = 12;       // "0x1ABCDE12" and two spaces
constexpr std::size_t kValueWidth = 16;    // "-0.12345 " … "wait_for_plant(1)"
constexpr std::size_t kUnitWidth = 6;      // "rad", "N"
constexpr std::size_t kRateWidth = 10;     // "1000.0"
constexpr std::size_t kFramesWidth = 10;   // frames of a long session
constexpr std::size_t kVerdictWidth = 24;  // "wrong_sequence(lost=14)" and a space

/// Every status in the order of hal::protocol::E2eStatus, for the counts column.
constexpr std::array<E2eStatus, kE2eStatusCount> kStatuses{
    E2eStatus::ok,      E2eStatus::ok_some_lost, E2eStatus::initial, E2eStatus::repeated, E2eStatus::wrong_sequence,
    E2eStatus::bad_crc, E2eStatus::wrong_length};

std::string padded(std::string_view text, std::size_t width) {
  std::string cell(text);
  cell.append(cell.size() < width ? width - cell.size() : 1, ' ');
  return cell;
}

std::string fixed(double value, int decimals) {
  std::array<char, 48> text{};
  std::snprintf(text.data(), text.size(), "%.*f", decimals, value);
  return text.data();
}

int kind_rank(const LoggedFrame& frame) {
  switch (frame.type) {
    case LoggedFrameType::data: return 0;
    case LoggedFrameType::remote: return 1;
    case LoggedFrameType::fd: return 2;
    case LoggedFrameType::error: return 3;
  }
  return 4;
}

std::size_t message_column_width() {
  std::size_t width = std::string_view("foreign").size();
  for (const MessageDescriptor& message : dbc_messages()) width = std::max(width, message.name.size());
  return width + 2;
}

std::size_t signal_column_width() {
  std::size_t width = std::string_view("signal").size();
  for (const MessageDescriptor& message : dbc_messages()) {
    for (const hal::protocol::SignalInfo& signal : message.signals) width = std::max(width, signal.name.size());
  }
  return width + 2;
}

/// The last accepted value of signal `i`: an enum's "name(raw)", else the physical value at
/// its resolution; "!out_of_range" appended beyond the DBC limits; "-" before any accepted frame.
std::string value_text(const std::optional<AnalysedFrame>& accepted, std::size_t i) {
  if (!accepted || !accepted->decoded) return "-";
  const DecodedPayload& decoded = *accepted->decoded;
  const hal::protocol::SignalInfo& signal = accepted->message->signals[i];
  std::string text = physical_text(signal, decoded.physical[i]);
  if (!decoded.value_names[i].empty()) text = std::string(decoded.value_names[i]) + "(" + text + ")";
  if ((decoded.result.signal_mask >> i & 1U) != 0U) text += "!out_of_range";
  return text;
}

}  // namespace

BusMonitor::BusMonitor()
    : messages_(dbc_messages().size()),
      other_foreign_{std::string("other"), std::string("foreign"), 0, 0, std::string("-")} {}

void BusMonitor::add(const LoggedFrame& frame) {
  ++frames_;
  AnalysedFrame analysed = analyser_.analyse(frame);
  if (analysed.message == nullptr) {
    ++foreign_frames_;
    const ForeignKey key{kind_rank(frame) * 2 + (frame.extended ? 1 : 0), frame.id};
    auto found = foreign_.find(key);
    if (found == foreign_.end() && foreign_.size() < kMaxForeignRows) {
      found = foreign_
                  .emplace(key, ForeignRow{"0x" + identifier_hex(frame), std::string(message_label(frame, analysed)), 0,
                                           0, std::string()})
                  .first;
    }
    ForeignRow& row = found != foreign_.end() ? found->second : other_foreign_;
    ++row.frames;
    ++row.interval_frames;
    row.last_frame = candump_frame_text(frame);
    return;
  }
  MessageRow& row = messages_[message_index(*analysed.message)];
  row.seen = true;
  ++row.frames;
  ++row.interval_frames;
  const E2eVerdict verdict = *analysed.e2e;
  ++row.e2e[static_cast<std::size_t>(verdict.status)];
  row.lost_frames += verdict.lost_frames;
  row.last_verdict = verdict;
  if (hal::protocol::is_accepted(verdict.status)) row.last_accepted = analysed;
}

void BusMonitor::write_snapshot(std::ostream& out, std::string_view interface_name, double elapsed_s, double interval_s,
                                const MonitorCaptureCounts& capture, std::string_view line_end) {
  const std::size_t message_width = message_column_width();
  const std::size_t signal_width = signal_column_width();
  out << interface_name << " at " << fixed(elapsed_s, 3) << " s: " << frames_ << " frames, " << foreign_frames_
      << " not in the DBC, " << capture.kernel_drops << " lost by the kernel (receive queue full)";
  if (!capture.fd_frames_enabled) out << "; this kernel delivers no CAN FD frames";
  out << line_end;
  out << padded("id", kIdWidth) << padded("message", message_width) << padded("signal", signal_width)
      << padded("value", kValueWidth) << padded("unit", kUnitWidth) << padded("rate_Hz", kRateWidth)
      << padded("dbc_Hz", kRateWidth) << padded("frames", kFramesWidth) << padded("e2e", kVerdictWidth) << "e2e_counts"
      << line_end;
  const double per_s = interval_s > 0.0 ? 1.0 / interval_s : 0.0;
  const auto messages = dbc_messages();
  for (std::size_t m = 0; m < messages.size(); ++m) {
    MessageRow& row = messages_[m];
    if (!row.seen) continue;
    const MessageDescriptor& message = messages[m];
    std::string counts;
    for (const E2eStatus status : kStatuses) {
      const std::uint64_t count = row.e2e[static_cast<std::size_t>(status)];
      if (count == 0) continue;
      if (!counts.empty()) counts += ',';
      counts.append(hal::protocol::to_string(status)).append("=").append(std::to_string(count));
    }
    if (row.lost_frames > 0) counts.append(",lost=").append(std::to_string(row.lost_frames));
    const std::string rate = fixed(static_cast<double>(row.interval_frames) * per_s, 1);
    const std::string dbc_rate =
        message.cycle_time_ms > 0 ? fixed(1000.0 / static_cast<double>(message.cycle_time_ms), 1) : "-";
    const std::string verdict = row.last_verdict ? verdict_text(*row.last_verdict) : "-";
    LoggedFrame standard;
    standard.id = message.id;
    const std::string id = "0x" + identifier_hex(standard);
    for (std::size_t i = 0; i < message.signals.size(); ++i) {
      const hal::protocol::SignalInfo& signal = message.signals[i];
      out << padded(id, kIdWidth) << padded(message.name, message_width) << padded(signal.name, signal_width)
          << padded(value_text(row.last_accepted, i), kValueWidth)
          << padded(signal.unit.empty() ? std::string_view("-") : signal.unit, kUnitWidth) << padded(rate, kRateWidth)
          << padded(dbc_rate, kRateWidth) << padded(std::to_string(row.frames), kFramesWidth)
          << padded(verdict, kVerdictWidth) << counts << line_end;
    }
    row.interval_frames = 0;
  }
  std::vector<ForeignRow*> foreign_rows;
  for (auto& [key, row] : foreign_) foreign_rows.push_back(&row);
  if (other_foreign_.frames > 0) foreign_rows.push_back(&other_foreign_);
  for (ForeignRow* const listed : foreign_rows) {
    ForeignRow& row = *listed;
    out << padded(row.id, kIdWidth) << padded(row.label, message_width) << padded("frame", signal_width)
        << padded(row.last_frame, kValueWidth) << padded("-", kUnitWidth)
        << padded(fixed(static_cast<double>(row.interval_frames) * per_s, 1), kRateWidth) << padded("-", kRateWidth)
        << padded(std::to_string(row.frames), kFramesWidth) << padded("-", kVerdictWidth) << "-" << line_end;
    row.interval_frames = 0;
  }
}

}  // namespace excavator::trace
