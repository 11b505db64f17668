#include "tools/excavator_trace/trace_text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hal/can/candump_log.hpp"
#include "hal/can/error_frame.hpp"

namespace excavator::trace {

using hal::can::LoggedFrame;
using hal::can::LoggedFrameType;

namespace {

constexpr std::string_view kUpperHexDigits = "0123456789ABCDEF";
constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;
constexpr std::int64_t kNanosecondsPerMicrosecond = 1'000;
constexpr int kMostDecimals = 12;

std::string hex(std::uint32_t value, std::size_t digits) {
  std::string text(digits, '0');
  for (std::size_t i = digits; i > 0; --i) {
    text[i - 1] = kUpperHexDigits[value & 0xFU];
    value >>= 4U;
  }
  return text;
}

/// Fewest decimals that show `value` exactly (to 1e-9 relative), at most kMostDecimals.
int decimals_of(double value) {
  double scaled = value;
  for (int places = 0; places < kMostDecimals; ++places, scaled *= 10.0) {
    if (std::abs(scaled - std::round(scaled)) <= 1e-9 * std::max(1.0, std::abs(scaled))) return places;
  }
  return kMostDecimals;
}

}  // namespace

std::string seconds_text(std::int64_t timestamp_ns) {
  const std::int64_t seconds = timestamp_ns / kNanosecondsPerSecond;
  const std::int64_t microseconds = (timestamp_ns % kNanosecondsPerSecond) / kNanosecondsPerMicrosecond;
  std::array<char, 40> text{};
  std::snprintf(text.data(), text.size(), "%lld.%06lld", static_cast<long long>(seconds),
                static_cast<long long>(microseconds < 0 ? -microseconds : microseconds));
  return text.data();
}

std::string identifier_hex(const LoggedFrame& frame) {
  if (frame.type == LoggedFrameType::error) return hex(frame.id | 0x20000000U, 8);
  return hex(frame.id, frame.extended ? 8 : 3);
}

std::string data_hex(const LoggedFrame& frame) {
  std::string text;
  for (const std::uint8_t byte : frame.payload()) {
    text += kUpperHexDigits[byte >> 4U];
    text += kUpperHexDigits[byte & 0xFU];
  }
  return text;
}

std::string candump_frame_text(const LoggedFrame& frame) {
  LoggedFrame bare = frame;
  bare.direction = hal::can::FrameDirection::unknown;
  hal::can::CandumpLineBuffer buffer{};
  const auto line = hal::can::format_candump_log_line(bare, buffer);
  if (!line) {
    throw std::invalid_argument(std::string("frame cannot be written: ").append(to_string(line.error())));
  }
  // "(" 10 digits "." 6 digits ") " name " " frame "\n"
  const std::size_t start = 1 + 10 + 1 + 6 + 2 + bare.interface_name.view().size() + 1;
  return std::string(line->substr(start, line->size() - start - 1));
}

std::string statistics_key(const LoggedFrame& frame) {
  std::string key("0x");
  key += identifier_hex(frame);
  if (frame.type == LoggedFrameType::remote) key += " remote";
  if (frame.type == LoggedFrameType::fd) key += " fd";
  return key;
}

std::string_view message_label(const LoggedFrame& frame, const AnalysedFrame& analysed) {
  if (analysed.message != nullptr) return analysed.message->name;
  return frame.type == LoggedFrameType::error ? "error" : "foreign";
}

std::string flags_text(const LoggedFrame& frame) {
  std::string text;
  const auto add = [&text](std::string_view flag) {
    if (!text.empty()) text += '+';
    text += flag;
  };
  if (frame.extended) add("ext");
  if (frame.type == LoggedFrameType::fd) {
    if ((frame.fd_flags & hal::can::fd_flag::kBitRateSwitch) != 0U) add("brs");
    if ((frame.fd_flags & hal::can::fd_flag::kErrorStateIndicator) != 0U) add("esi");
    if ((frame.fd_flags & hal::can::fd_flag::kFdFormat) != 0U) add("fdf");
    if ((frame.fd_flags & 0x08U) != 0U) add("flag8");
  }
  return text;
}

unsigned dlc_field(const LoggedFrame& frame) noexcept {
  if (frame.len8_dlc != 0U) return frame.len8_dlc;
  if (frame.type != LoggedFrameType::fd || frame.length <= 8U) return frame.length;
  constexpr std::array<unsigned, 7> kFdLengths{12, 16, 20, 24, 32, 48, 64};
  unsigned dlc = 9;
  for (const unsigned length : kFdLengths) {
    if (frame.length <= length) return dlc;
    ++dlc;
  }
  return 15;
}

std::string error_classes_text(std::uint32_t classes) {
  namespace error_class = hal::can::error_class;
  struct Named {
    std::uint32_t bit;
    std::string_view name;
  };
  constexpr std::array<Named, 10> kClasses{{{error_class::kTxTimeout, "tx-timeout"},
                                            {error_class::kLostArbitration, "lost-arbitration"},
                                            {error_class::kController, "controller"},
                                            {error_class::kProtocol, "protocol-violation"},
                                            {error_class::kTransceiver, "transceiver"},
                                            {error_class::kNoAck, "no-ack"},
                                            {error_class::kBusOff, "bus-off"},
                                            {error_class::kBusError, "bus-error"},
                                            {error_class::kRestarted, "restarted"},
                                            {error_class::kErrorCounters, "error-counters"}}};
  std::string text;
  std::uint32_t named = 0;
  for (const Named& c : kClasses) {
    if ((classes & c.bit) == 0U) continue;
    if (!text.empty()) text += ',';
    text += c.name;
    named |= c.bit;
  }
  if ((classes & ~named) != 0U) {
    if (!text.empty()) text += ',';
    text.append("unknown 0x").append(hex(classes & ~named, 8));
  }
  return text.empty() ? std::string("none") : text;
}

std::string physical_text(const hal::protocol::SignalInfo& signal, double physical) {
  const int places = std::max(decimals_of(signal.scale), decimals_of(signal.offset));
  if (physical == 0.0) physical = 0.0;  // no "-0"
  std::array<char, 64> text{};
  std::snprintf(text.data(), text.size(), "%.*f", places, physical);
  return text.data();
}

std::string signal_value_text(const AnalysedFrame& analysed, std::size_t signal) {
  if (analysed.message == nullptr || !analysed.decoded || signal >= analysed.message->signals.size()) return "-";
  const hal::protocol::SignalInfo& info = analysed.message->signals[signal];
  std::string text = analysed.decoded->value_names[signal].empty()
                         ? physical_text(info, analysed.decoded->physical[signal])
                         : std::string(analysed.decoded->value_names[signal]);
  if (!info.unit.empty()) text.append(" ").append(info.unit);
  return text;
}

}  // namespace excavator::trace
