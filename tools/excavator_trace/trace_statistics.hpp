#pragma once
/// A whole log summed up per identifier: frames,
/// period and jitter, E2E outcomes (counter gaps, CRC failures), out-of-range values, and the
/// bits each frame took on the bus for the load at the DBC's bit rate.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "hal/can/logged_frame.hpp"
#include "hal/protocol/e2e_receiver.hpp"
#include "tools/excavator_trace/frame_analysis.hpp"
#include "tools/excavator_trace/message_catalogue.hpp"

namespace excavator::trace {

inline constexpr std::size_t kE2eStatusCount = 7;  ///< hal::protocol::E2eStatus ok .. wrong_length

/// The frames of one identifier and kind (one row of `stats`).
struct IdStatistics {
  std::string key;           ///< statistics_key(): "0x181", "0x100 remote", …
  std::string_view message;  ///< message_label(): DBC name, "foreign" or "error"
  hal::can::LoggedFrameType type = hal::can::LoggedFrameType::data;
  const MessageDescriptor* dbc = nullptr;  ///< set for DBC messages
  std::uint64_t frames = 0;
  std::int64_t first_ns = 0;
  std::int64_t last_ns = 0;
  /// Welford's running mean and sum of squared deviations of the intervals between frames.
  std::uint64_t intervals = 0;
  double interval_mean_s = 0.0;
  double interval_m2_s2 = 0.0;
  /// DBC messages: frames whose alive counter skipped ahead (wrong_sequence, ok_some_lost)
  /// and the frames those skips say are missing.
  std::uint64_t counter_gaps = 0;
  std::uint64_t lost_frames = 0;
  /// DBC messages: frames E2E accepted whose values break their DBC limits.
  std::uint64_t out_of_range = 0;
  std::array<std::uint64_t, kE2eStatusCount> e2e{};  ///< indexed by E2eStatus
  /// Classical frames: bit times on the bus, actual and with worst-case stuffing.
  bool bits_counted = false;
  std::uint64_t wire_bits = 0;
  std::uint64_t worst_case_wire_bits = 0;

  /// (last - first) / (frames - 1); nullopt for fewer than 2 frames.
  [[nodiscard]] std::optional<double> mean_period_s() const noexcept;
  /// Standard deviation of the intervals between frames; nullopt for fewer than 2 frames.
  [[nodiscard]] std::optional<double> jitter_s() const noexcept;
  /// The DBC's cycle time; nullopt for frames that are no DBC message.
  [[nodiscard]] std::optional<double> dbc_period_s() const noexcept;
  [[nodiscard]] std::uint64_t crc_failures() const noexcept {
    return e2e[static_cast<std::size_t>(hal::protocol::E2eStatus::bad_crc)];
  }
};

class TraceStatistics {
 public:
  /// Counts `frame` of the log: its time always (the span covers the whole log), the rest
  /// only when `selected` (--id). O(log of the number of identifiers).
  void add(const hal::can::LoggedFrame& frame, const AnalysedFrame& analysed, bool selected);

  /// Selected frames.
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }
  /// From the earliest to the latest timestamp of the log, in s; 0 for fewer than 2 frames.
  [[nodiscard]] double span_s() const noexcept;
  /// Share of the bus's bit time the selected frames took over span_s() at the DBC's bit rate,
  /// 0..1 (above 1 for a log faster than the bus, e.g. vcan in lockstep); nullopt when the
  /// log spans no time. Error and CAN FD frames are not counted (frames_not_in_bus_load).
  [[nodiscard]] std::optional<double> bus_load() const noexcept;
  [[nodiscard]] std::optional<double> bus_load_worst_case() const noexcept;
  /// The load of one row's frames, as bus_load(); nullopt also when its bits are not counted.
  [[nodiscard]] std::optional<double> bus_load(const IdStatistics& row) const noexcept;
  /// Selected error and CAN FD frames: in the counts, not in the load.
  [[nodiscard]] std::uint64_t frames_not_in_bus_load() const noexcept { return frames_not_in_bus_load_; }

  /// The rows: data frames, remote, FD, then error frames, each by identifier.
  [[nodiscard]] std::vector<const IdStatistics*> rows() const;

 private:
  using RowKey = std::tuple<int, bool, std::uint32_t>;  // kind rank, extended, identifier
  std::map<RowKey, IdStatistics> rows_;
  std::uint64_t frames_ = 0;
  bool any_frame_ = false;
  std::int64_t earliest_ns_ = 0;
  std::int64_t latest_ns_ = 0;
  std::uint64_t wire_bits_ = 0;
  std::uint64_t worst_case_wire_bits_ = 0;
  std::uint64_t frames_not_in_bus_load_ = 0;
};

}  // namespace excavator::trace
