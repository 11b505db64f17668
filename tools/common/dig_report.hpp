#pragma once
/// Writing a dig's results: DIR/trajectory.csv, DIR/summary.json, and the table of
/// ‖e_i‖₂/N against the paper printed for a person. Off the control path (allocates, does I/O).
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "tools/common/dig_record.hpp"

namespace excavator::tools {

/// Writes DIR/trajectory.csv. Throws std::runtime_error naming the file on an I/O failure.
void write_trajectory_csv(const std::filesystem::path& dir, const std::vector<SampleRecord>& rows);

/// Writes DIR/summary.json with the summary's keys; `extra_json_members` (already formatted,
/// e.g. "\"loop\": {…}") are appended inside the object. Throws std::runtime_error on failure.
void write_summary_json(const std::filesystem::path& dir, const DigSummary& summary,
                        const std::string& extra_json_members = "");

/// The table a person reads: each joint's ‖e_i‖₂/N beside the paper's, and the verdict.
void print_error_table(std::ostream& out, const DigSummary& summary);

}  // namespace excavator::tools
