#pragma once
/// excavator-trace replay: a recorded dig fed into one node, in virtual time, and every frame
/// the node sends compared with the recorded one (docs/TRACES.md).
#include <filesystem>
#include <optional>
#include <ostream>

#include "firmware/config/dig_configuration.hpp"
#include "tools/excavator_trace/replay_script.hpp"
#include "tools/excavator_trace/trace_reader.hpp"

namespace excavator::trace {

struct ReplayOptions {
  ReplayNode node = ReplayNode::controller;
  config::Scenario scenario = config::Scenario::homogeneous;
  std::optional<std::filesystem::path> config_file;
  bool reduced_model = false;
  std::optional<std::filesystem::path> out_dir;
};

/// Reads the whole log, replays it into the node and compares per message stream, bit for bit.
/// Writes the account to `out` (and OUT/replayed.log, OUT/replay.json). Returns true when every
/// frame of the node was reproduced. Throws TraceInputError for a malformed line or a log that
/// cannot be replayed (nothing is replayed then), config::ConfigError for a bad --config, and
/// std::runtime_error when OUT cannot be written.
[[nodiscard]] bool write_replay(TraceReader& reader, const ReplayOptions& options, std::ostream& out);

}  // namespace excavator::trace
