#pragma once
/// The controller's per-sample log as a file: DIR/controller_samples.csv, written by
/// excavator-controller after its loop and read back by excavator-hil-report. Off the control
/// path: allocates, does I/O, throws std::runtime_error naming the file on failure.
#include <filesystem>
#include <span>
#include <vector>

#include "firmware/app/controller_log.hpp"

namespace excavator::program {

void write_controller_log(const std::filesystem::path& file, std::span<const app::ControllerSampleRecord> records);
[[nodiscard]] std::vector<app::ControllerSampleRecord> read_controller_log(const std::filesystem::path& file);

}  // namespace excavator::program
