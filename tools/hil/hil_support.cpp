#include "tools/hil/hil_support.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tools/common/dig_report.hpp"

namespace excavator::tools {

volatile std::sig_atomic_t g_stop_requested = 0;

namespace {

void on_stop_signal(int) { g_stop_requested = 1; }

// Both logs are CSV with a header naming every column, one record per line, numbers printed
// with 17 significant digits so that a read-back double is the one written.
class CsvWriter {
 public:
  explicit CsvWriter(const std::filesystem::path& file) : file_(file), out_(file) {
    if (!out_) throw std::runtime_error("cannot write " + file.string());
  }
  void header(const char* text) { out_ << text << '\n'; }
  void value(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out_ << (first_ ? "" : ",") << buffer;
    first_ = false;
  }
  void end_row() {
    out_ << '\n';
    first_ = true;
  }
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error("cannot write " + file_.string());
  }

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  bool first_ = true;
};

std::vector<std::vector<double>> read_csv(const std::filesystem::path& file, std::size_t columns) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str()) {
        throw std::runtime_error(file.string() + ":" + std::to_string(line_number) + ": not a number: '" + cell + "'");
      }
      row.push_back(v);
    }
    if (row.size() != columns) {
      throw std::runtime_error(file.string() + ":" + std::to_string(line_number) + ": " + std::to_string(row.size()) +
                               " columns, expected " + std::to_string(columns));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

constexpr const char* kControllerHeader =
    "task_sample,plan_sample,tick,source_tick,time_ns,state,theta2,theta3,theta4,dtheta2,dtheta3,dtheta4,"
    "sensor_ft,sensor_fn,u_boom,u_arm,u_bucket,status,tau_ff2,tau_ff3,tau_ff4,tau_cmd2,tau_cmd3,tau_cmd4,"
    "fx_d,fz_d,fx_meas,fz_meas,saturated";
constexpr std::size_t kControllerColumns = 29;

constexpr const char* kPlantHeader =
    "step,time_ns,locked,theta2,theta3,theta4,dtheta2,dtheta3,dtheta4,actuator_boom,actuator_arm,actuator_bucket,"
    "x_tip,z_tip,soil_depth,soil_load,ft,fn,fx,fz,tau2,tau3,tau4,f_boom,f_arm,f_bucket,soil_volume,bucket_mass";
constexpr std::size_t kPlantColumns = 28;

}  // namespace

void install_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

std::unique_ptr<hal::can::SocketCanBus> open_bus(const std::string& iface, std::span<const hal::link::IdBlock> blocks) {
  std::vector<std::uint16_t> ids;
  for (const hal::link::IdBlock& b : blocks) {
    for (unsigned id = b.first; id <= b.last; ++id) ids.push_back(static_cast<std::uint16_t>(id));
  }
  auto filter = hal::can::IdFilter::only(std::span<const std::uint16_t>(ids));
  if (!filter) throw BusUnavailable("internal error: identifier " + std::to_string(filter.error()) + " out of range");
  auto bus = hal::can::SocketCanBus::open(iface, *filter);
  if (!bus) throw BusUnavailable(bus.error().message);
  return std::make_unique<hal::can::SocketCanBus>(std::move(bus).value());
}

std::string loop_statistics_json(const app::LoopStatistics& s) {
  const auto histogram = [](const app::LatencyHistogram& h) {
    return "{\"p50\": " + json_number(h.percentile(0.50)) + ", \"p99\": " + json_number(h.percentile(0.99)) +
           ", \"max\": " + json_number(h.max_us()) + "}";
  };
  return "{\"ticks\": " + std::to_string(s.ticks) + ", \"wakeup_latency_us\": " + histogram(s.wakeup_latency_us) +
         ", \"compute_us\": " + histogram(s.compute_us) +
         ", \"subinterval_overruns\": " + std::to_string(s.subinterval_overruns) +
         ", \"sample_deadline_misses\": " + std::to_string(s.sample_deadline_misses) + "}";
}

void write_controller_log(const std::filesystem::path& file, std::span<const app::ControllerSampleRecord> records) {
  CsvWriter w(file);
  w.header(kControllerHeader);
  for (const app::ControllerSampleRecord& r : records) {
    for (const double v : {static_cast<double>(r.task_sample), static_cast<double>(r.plan_sample),
                           static_cast<double>(r.tick), static_cast<double>(r.source_tick),
                           static_cast<double>(r.time_ns), static_cast<double>(r.state)}) {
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
  for (const std::vector<double>& c : read_csv(file, kControllerColumns)) {
    app::ControllerSampleRecord r;
    r.task_sample = static_cast<std::int64_t>(c[0]);
    r.plan_sample = static_cast<std::int64_t>(c[1]);
    r.tick = static_cast<std::uint64_t>(c[2]);
    r.source_tick = static_cast<std::int64_t>(c[3]);
    r.time_ns = static_cast<std::int64_t>(c[4]);
    r.state = static_cast<app::ControllerState>(static_cast<int>(c[5]));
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

void write_plant_log(const std::filesystem::path& file, std::span<const plant::PlantStepRecord> records) {
  CsvWriter w(file);
  w.header(kPlantHeader);
  for (const plant::PlantStepRecord& r : records) {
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

std::vector<plant::PlantStepRecord> read_plant_log(const std::filesystem::path& file) {
  std::vector<plant::PlantStepRecord> out;
  for (const std::vector<double>& c : read_csv(file, kPlantColumns)) {
    plant::PlantStepRecord r;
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

}  // namespace excavator::tools
