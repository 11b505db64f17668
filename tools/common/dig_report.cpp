#include "tools/common/dig_report.hpp"

#include "firmware/program/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>

namespace excavator::tools {

using program::json_number;

namespace {

std::ofstream open_for_writing(const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(file.string() + ": cannot open for writing");
  return out;
}

void close_checked(std::ofstream& out, const std::filesystem::path& file) {
  out.close();
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

std::string triple(const std::array<double, 3>& v) {
  // Appended piecewise: GCC 12's -Wrestrict misfires on chains of string operator+.
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out.append(", ");
    out.append(json_number(v[i]));
  }
  out.append("]");
  return out;
}

}  // namespace

void write_trajectory_csv(const std::filesystem::path& dir, const std::vector<SampleRecord>& rows) {
  const std::filesystem::path file = dir / "trajectory.csv";
  std::ofstream out = open_for_writing(file);
  out << trajectory_csv_header() << '\n';
  std::string line;
  auto add = [&line](double v) {
    if (!line.empty()) line += ',';
    line += json_number(v);
  };
  auto add3 = [&add](const JointVector& v) {
    for (int i = 0; i < 3; ++i) add(v(i));
  };
  auto add2 = [&add](const PlaneVector& v) {
    add(v.x());
    add(v.y());
  };
  for (const SampleRecord& r : rows) {
    line.clear();
    add(r.t_s);
    add3(r.theta_d_rad);
    add3(r.dtheta_d_rad_s);
    add3(r.ddtheta_d_rad_s2);
    add3(r.theta_rad);
    add3(r.dtheta_rad_s);
    add2(r.tip_d_m);
    add2(r.tip_m);
    add(r.ft_N);
    add(r.fn_N);
    add2(r.force_N);
    add2(r.force_d_N);
    add3(r.tau_ff_Nm);
    add3(r.tau_Nm);
    add3(r.cylinder_force_N);
    add(r.soil_volume_m3);
    add(r.bucket_mass_kg);
    add(r.bucket_mass_d_kg);
    out << line << '\n';
  }
  close_checked(out, file);
}

void write_summary_json(const std::filesystem::path& dir, const DigSummary& s, const std::string& extra_json_members) {
  const std::filesystem::path file = dir / "summary.json";
  std::ofstream out = open_for_writing(file);
  out << "{\n"
      << "  \"scenario\": \"" << s.scenario << "\",\n"
      << "  \"samples\": " << s.samples << ",\n"
      << "  \"sample_period_s\": " << json_number(s.sample_period_s) << ",\n"
      << "  \"subinterval_s\": " << json_number(s.subinterval_s) << ",\n"
      << "  \"reduced_model\": " << (s.reduced_model ? "true" : "false") << ",\n"
      << "  \"error_norm_over_n_rad\": " << triple(s.error_norm_over_n_rad) << ",\n"
      << "  \"paper_error_norm_over_n_rad\": "
      << (s.paper_error_norm_over_n_rad ? triple(*s.paper_error_norm_over_n_rad) : std::string("null")) << ",\n"
      << "  \"max_abs_error_rad\": " << triple(s.max_abs_error_rad) << ",\n"
      << "  \"max_tip_error_m\": " << json_number(s.max_tip_error_m) << ",\n"
      << "  \"soil_volume_m3\": " << json_number(s.soil_volume_m3) << ",\n"
      << "  \"max_abs_cylinder_force_N\": " << triple(s.max_abs_cylinder_force_N) << ",\n"
      << "  \"heap_allocations_in_loop\": " << s.heap_allocations_in_loop;
  if (!extra_json_members.empty()) out << ",\n  " << extra_json_members;
  out << "\n}\n";
  close_checked(out, file);
}

void print_error_table(std::ostream& out, const DigSummary& s) {
  char line[160];
  std::snprintf(line, sizeof line, "scenario %s, %s model, N = %zu samples of %.3g s\n", s.scenario.c_str(),
                s.reduced_model ? "reduced (C = 0)" : "full", s.samples, s.sample_period_s);
  out << line;
  out << "  joint    ||e||2/N [rad]   paper [rad]    ratio   max|e| [rad]\n";
  const char* names[] = {"theta2", "theta3", "theta4"};
  for (std::size_t i = 0; i < 3; ++i) {
    if (s.paper_error_norm_over_n_rad) {
      const double paper = (*s.paper_error_norm_over_n_rad)[i];
      std::snprintf(line, sizeof line, "  %-7s  %14.4e   %11.4e   %6.3f   %12.4e\n", names[i], s.error_norm_over_n_rad[i],
                    paper, s.error_norm_over_n_rad[i] / paper, s.max_abs_error_rad[i]);
    } else {
      std::snprintf(line, sizeof line, "  %-7s  %14.4e   %11s   %6s   %12.4e\n", names[i], s.error_norm_over_n_rad[i], "-",
                    "-", s.max_abs_error_rad[i]);
    }
    out << line;
  }
  std::snprintf(line, sizeof line, "  max tip error %.3e m, soil cut %.4f m^3, heap allocations in loop %llu\n",
                s.max_tip_error_m, s.soil_volume_m3, static_cast<unsigned long long>(s.heap_allocations_in_loop));
  out << line;
  if (s.paper_error_norm_over_n_rad) {
    out << "  meets the paper's table: " << (meets_paper_table(s) ? "yes" : "NO") << '\n';
  }
}

}  // namespace excavator::tools
