#pragma once
/// The plant's per-subinterval log as a file: DIR/plant_steps.csv, written by excavator-plant
/// after its run and read back by excavator-hil-report. Off the control path: allocates, does
/// I/O, throws std::runtime_error naming the file on failure.
#include <filesystem>
#include <span>
#include <vector>

#include "plant_sim/plant_log.hpp"

namespace excavator::plant {

void write_plant_log(const std::filesystem::path& file, std::span<const PlantStepRecord> records);
std::vector<PlantStepRecord> read_plant_log(const std::filesystem::path& file);

}  // namespace excavator::plant
