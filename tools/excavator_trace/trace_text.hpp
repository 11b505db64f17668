#pragma once
/// The small pieces of text every output of
/// excavator-trace shares, so that a frame reads the same in the table, the CSV and the JSON.
#include <cstdint>
#include <string>
#include <string_view>

#include "hal/can/logged_frame.hpp"
#include "hal/protocol/codec_result.hpp"
#include "tools/excavator_trace/frame_analysis.hpp"

namespace excavator::trace {

/// Seconds with 6 decimals, exact: "1700000000.000000" (no zero padding of the seconds).
[[nodiscard]] std::string seconds_text(std::int64_t timestamp_ns);

/// The identifier as the log writes it: 3 hex digits standard, 8 extended; an error frame's
/// is CAN_ERR_FLAG | its classes ("20000080").
[[nodiscard]] std::string identifier_hex(const hal::can::LoggedFrame& frame);

/// Upper-case hex of the data bytes, no separators ("" for none and for remote requests).
[[nodiscard]] std::string data_hex(const hal::can::LoggedFrame& frame);

/// The frame as candump writes it after the interface name: "123#DEADBEEF", "123#R4",
/// "1ABCDE12##1AABB", "20000080#00…". Throws std::invalid_argument for a frame the writer refuses.
[[nodiscard]] std::string candump_frame_text(const hal::can::LoggedFrame& frame);

/// The key of the frame's row in `stats`: "0x" + identifier_hex, then " remote" or " fd" for
/// those kinds ("0x181", "0x1ABCDE12", "0x20000080", "0x100 remote").
[[nodiscard]] std::string statistics_key(const hal::can::LoggedFrame& frame);

/// What the frame is: its DBC message name, "error" for an error frame, else "foreign".
[[nodiscard]] std::string_view message_label(const hal::can::LoggedFrame& frame, const AnalysedFrame& analysed);

/// '+'-joined attributes of the frame: "ext" (29-bit identifier) and for FD the flags
/// "brs", "esi", "fdf" (and "flag8" for the reserved bit); "" for none.
[[nodiscard]] std::string flags_text(const hal::can::LoggedFrame& frame);

/// The DLC field: the raw DLC when the frame has one, the FD code of its length for FD
/// frames, else the length.
[[nodiscard]] unsigned dlc_field(const hal::can::LoggedFrame& frame) noexcept;

/// Comma-separated names of an error frame's classes ("bus-error", "controller,error-counters").
[[nodiscard]] std::string error_classes_text(std::uint32_t classes);

/// A physical value with as many decimals as the signal's scale and offset have, so every
/// value shows exactly at its resolution ("0.25000" for a scale of 1e-5, "100000" for 16).
[[nodiscard]] std::string physical_text(const hal::protocol::SignalInfo& signal, double physical);

/// Signal `signal` (an index into the message's signals) of a decoded frame as the tables show
/// it: its value name for an enum, else physical_text, then the DBC unit ("1234.5 N"); "-" for
/// a frame that is no DBC message or was not decoded (wrong length).
[[nodiscard]] std::string signal_value_text(const AnalysedFrame& analysed, std::size_t signal);

}  // namespace excavator::trace
