#include "plant_sim/plant_log_file.hpp"

#include <cstddef>

#include "firmware/program/csv_file.hpp"

namespace excavator::plant {
namespace {

using program::CsvWriter;
using program::read_csv;

constexpr const char* kPlantHeader =
    "step,time_ns,locked,theta2,theta3,theta4,dtheta2,dtheta3,dtheta4,actuator_boom,actuator_arm,actuator_bucket,"
    "x_tip,z_tip,soil_depth,soil_load,ft,fn,fx,fz,tau2,tau3,tau4,f_boom,f_arm,f_bucket,soil_volume,bucket_mass";
constexpr std::size_t kPlantColumns = 28;

// The columns read back into integer fields, with the ranges of those fields.
constexpr double kExact = program::kCsvExactIntegerLimit;
constexpr program::CsvIntegerColumn kPlantIntegerColumns[] = {
    {0, 0.0, kExact},      // step
    {1, -kExact, kExact},  // time_ns
    {2, 0.0, 1.0},         // locked
};

}  // namespace

void write_plant_log(const std::filesystem::path& file, std::span<const PlantStepRecord> records) {
  CsvWriter w(file);
  w.header(kPlantHeader);
  for (const PlantStepRecord& r : records) {
    w.value(static_cast<double>(r.step));
    w.value(static_cast<double>(r.time_ns));
    w.value(r.locked ? 1.0 : 0.0);
    for (int i = 0; i < 3; ++i) w.value(r.state.theta_rad(i));
    for (int i = 0; i < 3; ++i) w.value(r.state.theta_dot_rad_s(i));
    for (int i = 0; i < 3; ++i) w.value(r.state.actuator_force_N(i));
    for (int i = 0; i < 2; ++i) w.value(r.tip_m(i));
    for (const double v : {r.soil.depth_m, r.soil.load_N, r.soil.tangential_N, r.soil.normal_N,
                           r.soil.force_on_tip_N(0), r.soil.force_on_tip_N(1)}) {
      w.value(v);
    }
    for (int i = 0; i < 3; ++i) w.value(r.applied_torque_Nm(i));
    for (int i = 0; i < 3; ++i) w.value(r.applied_force_N(i));
    w.value(r.soil_volume_m3);
    w.value(r.bucket_mass_kg);
    w.end_row();
  }
  w.close();
}

std::vector<PlantStepRecord> read_plant_log(const std::filesystem::path& file) {
  std::vector<PlantStepRecord> out;
  for (const std::vector<double>& c : read_csv(file, kPlantColumns, kPlantIntegerColumns)) {
    PlantStepRecord r;
    r.step = static_cast<std::uint64_t>(c[0]);
    r.time_ns = static_cast<std::int64_t>(c[1]);
    r.locked = c[2] != 0.0;
    r.state.theta_rad << c[3], c[4], c[5];
    r.state.theta_dot_rad_s << c[6], c[7], c[8];
    r.state.actuator_force_N << c[9], c[10], c[11];
    r.tip_m << c[12], c[13];
    r.soil.depth_m = c[14];
    r.soil.load_N = c[15];
    r.soil.tangential_N = c[16];
    r.soil.normal_N = c[17];
    r.soil.force_on_tip_N << c[18], c[19];
    r.applied_torque_Nm << c[20], c[21], c[22];
    r.applied_force_N << c[23], c[24], c[25];
    r.soil_volume_m3 = c[26];
    r.bucket_mass_kg = c[27];
    out.push_back(r);
  }
  return out;
}

}  // namespace excavator::plant
