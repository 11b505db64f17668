#include "tools/excavator_trace/trace_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "tools/excavator_trace/trace_text.hpp"
#include "tools/excavator_trace/wire_bits.hpp"

namespace excavator::trace {

using hal::can::LoggedFrameType;

namespace {

constexpr double kSecondsPerNanosecond = 1e-9;

int kind_rank(LoggedFrameType type) noexcept {
  switch (type) {
    case LoggedFrameType::data: return 0;
    case LoggedFrameType::remote: return 1;
    case LoggedFrameType::fd: return 2;
    case LoggedFrameType::error: return 3;
  }
  return 4;
}

}  // namespace

std::optional<double> IdStatistics::mean_period_s() const noexcept {
  if (frames < 2) return std::nullopt;
  return static_cast<double>(last_ns - first_ns) * kSecondsPerNanosecond / static_cast<double>(frames - 1);
}

std::optional<double> IdStatistics::jitter_s() const noexcept {
  if (intervals == 0) return std::nullopt;
  return std::sqrt(interval_m2_s2 / static_cast<double>(intervals));
}

std::optional<double> IdStatistics::dbc_period_s() const noexcept {
  if (dbc == nullptr) return std::nullopt;
  return static_cast<double>(dbc->cycle_time_ms) * 1e-3;
}

void TraceStatistics::add(const hal::can::LoggedFrame& frame, const AnalysedFrame& analysed, bool selected) {
  if (!any_frame_) {
    earliest_ns_ = latest_ns_ = frame.timestamp_ns;
    any_frame_ = true;
  }
  earliest_ns_ = std::min(earliest_ns_, frame.timestamp_ns);
  latest_ns_ = std::max(latest_ns_, frame.timestamp_ns);
  if (!selected) return;
  ++frames_;

  IdStatistics& row = rows_[RowKey{kind_rank(frame.type), frame.extended, frame.id}];
  if (row.frames == 0) {
    row.key = statistics_key(frame);
    row.message = message_label(frame, analysed);
    row.type = frame.type;
    row.dbc = analysed.message;
    row.first_ns = frame.timestamp_ns;
  } else {
    const double interval_s = static_cast<double>(frame.timestamp_ns - row.last_ns) * kSecondsPerNanosecond;
    ++row.intervals;
    const double delta = interval_s - row.interval_mean_s;
    row.interval_mean_s += delta / static_cast<double>(row.intervals);
    row.interval_m2_s2 += delta * (interval_s - row.interval_mean_s);
  }
  ++row.frames;
  row.last_ns = frame.timestamp_ns;

  if (analysed.e2e) {
    const hal::protocol::E2eStatus status = analysed.e2e->status;
    ++row.e2e[static_cast<std::size_t>(status)];
    if (status == hal::protocol::E2eStatus::wrong_sequence || status == hal::protocol::E2eStatus::ok_some_lost) {
      ++row.counter_gaps;
      row.lost_frames += analysed.e2e->lost_frames;
    }
    if (hal::protocol::is_accepted(status) && analysed.out_of_range()) ++row.out_of_range;
  }

  const std::optional<unsigned> bits = exact_wire_bits(frame);
  const std::optional<unsigned> worst = worst_case_wire_bits(frame);
  if (bits && worst) {
    row.bits_counted = true;
    row.wire_bits += *bits;
    row.worst_case_wire_bits += *worst;
    wire_bits_ += *bits;
    worst_case_wire_bits_ += *worst;
  } else {
    ++frames_not_in_bus_load_;
  }
}

double TraceStatistics::span_s() const noexcept {
  return static_cast<double>(latest_ns_ - earliest_ns_) * kSecondsPerNanosecond;
}

namespace {
std::optional<double> load(std::uint64_t bits, double span_s) noexcept {
  if (!(span_s > 0.0)) return std::nullopt;
  return static_cast<double>(bits) / (span_s * static_cast<double>(dbc_bit_rate_bit_per_s()));
}
}  // namespace

std::optional<double> TraceStatistics::bus_load() const noexcept { return load(wire_bits_, span_s()); }

std::optional<double> TraceStatistics::bus_load_worst_case() const noexcept {
  return load(worst_case_wire_bits_, span_s());
}

std::optional<double> TraceStatistics::bus_load(const IdStatistics& row) const noexcept {
  if (!row.bits_counted) return std::nullopt;
  return load(row.wire_bits, span_s());
}

std::vector<const IdStatistics*> TraceStatistics::rows() const {
  std::vector<const IdStatistics*> ordered;
  ordered.reserve(rows_.size());
  for (const auto& [key, row] : rows_) ordered.push_back(&row);
  return ordered;
}

}  // namespace excavator::trace
