// libFuzzer harness: the candump log reader (hal/can/candump_log.hpp), line by line, and the
// writer on everything the reader accepts.
//
// Input: any bytes, split into lines at '\n' as a log file is read.
// Oracles, besides ASan/UBSan: a refused line names a column within the line (or one past
// its end) and a reason; an accepted line's frame has the documented field ranges, the
// writer formats it (the header promises candump's text for every frame the reader returns),
// and reading that text back gives the same frame; the canonical text is a fixed point.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "hal/can/candump_log.hpp"

namespace {

[[noreturn]] void fail(std::string_view line, const char* what) {
  std::fprintf(stderr, "fuzz_candump: %s, line '%.*s'\n", what, static_cast<int>(line.size()), line.data());
  std::abort();
}

bool within_documented_ranges(const hal::can::LoggedFrame& f) {
  using hal::can::LoggedFrameType;
  const std::uint32_t max_id = f.extended || f.type == LoggedFrameType::error ? hal::can::kMaxExtendedId : 0x7FFU;
  if (f.id > max_id) return false;
  if (f.type == LoggedFrameType::fd ? !hal::can::is_fd_length(f.length) : f.length > 8U) return false;
  if (f.len8_dlc != 0 && (f.len8_dlc < 9U || f.len8_dlc > hal::can::kMaxRawDlc || f.length != 8U)) return false;
  if (f.type != LoggedFrameType::fd && f.fd_flags != 0) return false;
  if (f.fd_flags > 15U) return false;
  if (f.type == LoggedFrameType::error && f.extended) return false;
  if (f.timestamp_ns < 0 || f.interface_name.empty()) return false;
  // Bytes beyond the length are zero (the reader's promise).
  for (std::size_t i = f.type == LoggedFrameType::remote ? 0U : f.length; i < f.data.size(); ++i) {
    if (f.data[i] != 0) return false;
  }
  return true;
}

void check_line(std::string_view line) {
  const auto parsed = hal::can::parse_candump_log_line(line);
  if (!parsed) {
    const hal::can::CandumpParseError& e = parsed.error();
    if (e.column < 1 || e.column > line.size() + 1) fail(line, "the error column lies outside the line");
    if (e.reason.empty()) fail(line, "an error without a reason");
    return;
  }
  const hal::can::LoggedFrame& frame = *parsed;
  if (!within_documented_ranges(frame)) fail(line, "an accepted frame outside LoggedFrame's documented ranges");
  hal::can::CandumpLineBuffer buffer{};
  const auto written = hal::can::format_candump_log_line(frame, buffer);
  if (!written) fail(line, "the writer refuses a frame the reader returned");
  const std::string_view text = *written;
  if (text.empty() || text.back() != '\n') fail(line, "a written line without its newline");
  const auto reread = hal::can::parse_candump_log_line(text);
  if (!reread || !(*reread == frame)) fail(line, "the written line does not read back as the same frame");
  hal::can::CandumpLineBuffer second{};
  const auto rewritten = hal::can::format_candump_log_line(*reread, second);
  if (!rewritten || *rewritten != text) fail(line, "the canonical text is not a fixed point");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start <= input.size()) {
    const std::size_t end = input.find('\n', start);
    if (end == std::string_view::npos) {
      if (start < input.size()) check_line(input.substr(start));
      break;
    }
    check_line(input.substr(start, end - start + 1));  // with its '\n', as a reader gets it
    start = end + 1;
  }
  return 0;
}
