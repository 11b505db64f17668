#include "firmware/program/controller_log_file.hpp"

#include <cstddef>

#include "firmware/program/csv_file.hpp"

namespace excavator::program {
namespace {

constexpr const char* kControllerHeader =
    "task_sample,plan_sample,tick,source_tick,time_ns,state,theta2,theta3,theta4,dtheta2,dtheta3,dtheta4,"
    "sensor_ft,sensor_fn,u_boom,u_arm,u_bucket,status,tau_ff2,tau_ff3,tau_ff4,tau_cmd2,tau_cmd3,tau_cmd4,"
    "fx_d,fz_d,fx_meas,fz_meas,saturated";
constexpr std::size_t kControllerColumns = 29;

// The columns read back into integer fields, with the ranges of those fields (a double holds
// every integer up to 2^53, so no written count or time is refused).
constexpr double kExact = kCsvExactIntegerLimit;
constexpr CsvIntegerColumn kControllerIntegerColumns[] = {
    {0, -kExact, kExact},     // task_sample
    {1, -kExact, kExact},     // plan_sample
    {2, 0.0, kExact},         // tick
    {3, -kExact, kExact},     // source_tick
    {4, -kExact, kExact},     // time_ns
    {5, 0.0, 255.0},          // state (hal::io::ControllerState, 8 bits)
    {17, 0.0, 2147483647.0},  // status (control::ControlStatus)
    {28, 0.0, 3.0},           // saturated: how many of the three cylinders
};

}  // namespace

void write_controller_log(const std::filesystem::path& file, std::span<const app::ControllerSampleRecord> records) {
  CsvWriter w(file);
  w.header(kControllerHeader);
  for (const app::ControllerSampleRecord& r : records) {
    for (const double v :
         {static_cast<double>(r.task_sample), static_cast<double>(r.plan_sample), static_cast<double>(r.tick),
          static_cast<double>(r.source_tick), static_cast<double>(r.time_ns), static_cast<double>(r.state)}) {
      w.value(v);
    }
    for (int i = 0; i < 3; ++i) w.value(r.measured.theta_rad(i));
    for (int i = 0; i < 3; ++i) w.value(r.measured.theta_dot_rad_s(i));
    w.value(r.measured.bucket_force.tangential_N);
    w.value(r.measured.bucket_force.normal_N);
    for (int i = 0; i < 3; ++i) w.value(r.output.command_N(i));
    w.value(static_cast<double>(r.output.status));
    for (int i = 0; i < 3; ++i) w.value(r.output.feedforward_torque_Nm(i));
    for (int i = 0; i < 3; ++i) w.value(r.output.commanded_torque_Nm(i));
    for (int i = 0; i < 2; ++i) w.value(r.output.expected_force_on_tip_N(i));
    for (int i = 0; i < 2; ++i) w.value(r.output.measured_force_on_tip_N(i));
    w.value(r.output.saturated_cylinders);
    w.end_row();
  }
  w.close();
}

std::vector<app::ControllerSampleRecord> read_controller_log(const std::filesystem::path& file) {
  std::vector<app::ControllerSampleRecord> out;
  for (const std::vector<double>& c : read_csv(file, kControllerColumns, kControllerIntegerColumns)) {
    app::ControllerSampleRecord r;
    r.task_sample = static_cast<std::int64_t>(c[0]);
    r.plan_sample = static_cast<std::int64_t>(c[1]);
    r.tick = static_cast<std::uint64_t>(c[2]);
    r.source_tick = static_cast<std::int64_t>(c[3]);
    r.time_ns = static_cast<std::int64_t>(c[4]);
    r.state = static_cast<hal::io::ControllerState>(static_cast<int>(c[5]));
    r.measured.theta_rad << c[6], c[7], c[8];
    r.measured.theta_dot_rad_s << c[9], c[10], c[11];
    r.measured.bucket_force = {c[12], c[13]};
    r.output.command_N << c[14], c[15], c[16];
    r.output.status = static_cast<control::ControlStatus>(static_cast<int>(c[17]));
    r.output.feedforward_torque_Nm << c[18], c[19], c[20];
    r.output.commanded_torque_Nm << c[21], c[22], c[23];
    r.output.expected_force_on_tip_N << c[24], c[25];
    r.output.measured_force_on_tip_N << c[26], c[27];
    r.output.saturated_cylinders = static_cast<int>(c[28]);
    out.push_back(r);
  }
  return out;
}

}  // namespace excavator::program
