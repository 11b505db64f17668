#pragma once
/// Writing a dig's results: DIR/trajectory.csv, DIR/summary.json, and the table of
/// ‖e_i‖₂/N against the paper printed for a person. Off the control path (allocates, does I/O).
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <vector>

#include "firmware/program/json_writer.hpp"
#include "tools/common/dig_record.hpp"

namespace excavator::tools {

/// Writes DIR/trajectory.csv. Throws std::runtime_error naming the file on an I/O failure.
void write_trajectory_csv(const std::filesystem::path& dir, const std::vector<SampleRecord>& rows);

/// Writes DIR/summary.json with the summary's keys, in order; `extra_members`, when given,
/// writes further members (json.key(…) and a value each) after them, e.g. the HIL report's
/// "loop". Numbers as json_number writes them. Throws std::runtime_error naming the file when
/// it cannot be written.
void write_summary_json(const std::filesystem::path& dir, const DigSummary& summary,
                        const std::function<void(program::JsonWriter&)>& extra_members = {});

/// The table a person reads: each joint's ‖e_i‖₂/N beside the paper's, and the verdict.
void print_error_table(std::ostream& out, const DigSummary& summary);

}  // namespace excavator::tools
