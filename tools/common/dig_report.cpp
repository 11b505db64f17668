#include "tools/common/dig_report.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>

namespace excavator::tools {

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

void write_triple(program::JsonWriter& json, const std::array<double, 3>& values) {
  json.begin_array();
  for (const double v : values) json.number(v);
  json.end_array();
}

// program::json_number's text of `v` (the shortest that reads back as v, "null" when not finite),
// appended without a std::string of its own: a stroke's 7,600 numbers cost a quarter fewer
// instructions this way than as a string each streamed through std::ostream (to_chars itself
// is most of what remains).
void append_number(std::string& text, double v) {
  if (!std::isfinite(v)) {
    text += "null";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  text.append(buffer, result.ptr);
}

}  // namespace

void write_trajectory_csv(const std::filesystem::path& dir, const std::vector<SampleRecord>& rows) {
  const std::filesystem::path file = dir / "trajectory.csv";
  std::ofstream out = open_for_writing(file);
  // The whole file is formatted into one buffer (38 numbers of at most 24 characters per row)
  // and written at once.
  std::string text = trajectory_csv_header();
  text += '\n';
  text.reserve(text.size() + rows.size() * 38 * 25);
  auto add = [&text](double v) {
    append_number(text, v);
    text += ',';
  };
  auto add3 = [&add](const JointVector& v) {
    for (int i = 0; i < 3; ++i) add(v(i));
  };
  auto add2 = [&add](const PlaneVector& v) {
    add(v.x());
    add(v.y());
  };
  for (const SampleRecord& r : rows) {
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
    text.back() = '\n';  // the row's last separator ends the line
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  close_checked(out, file);
}

void write_summary_json(const std::filesystem::path& dir, const DigSummary& s,
                        const std::function<void(program::JsonWriter&)>& extra_members) {
  program::JsonWriter json;
  json.begin_object();
  json.key("scenario").string(s.scenario);
  json.key("samples").integer(s.samples);
  json.key("sample_period_s").number(s.sample_period_s);
  json.key("subinterval_s").number(s.subinterval_s);
  json.key("reduced_model").boolean(s.reduced_model);
  json.key("error_norm_over_n_rad");
  write_triple(json, s.error_norm_over_n_rad);
  json.key("paper_error_norm_over_n_rad");
  if (s.paper_error_norm_over_n_rad) {
    write_triple(json, *s.paper_error_norm_over_n_rad);
  } else {
    json.null();
  }
  json.key("max_abs_error_rad");
  write_triple(json, s.max_abs_error_rad);
  json.key("max_tip_error_m").number(s.max_tip_error_m);
  json.key("soil_volume_m3").number(s.soil_volume_m3);
  json.key("max_abs_cylinder_force_N");
  write_triple(json, s.max_abs_cylinder_force_N);
  json.key("heap_allocations_in_loop").integer(s.heap_allocations_in_loop);
  if (extra_members) extra_members(json);
  json.end_object();
  program::write_json_file(dir / "summary.json", json);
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
      std::snprintf(line, sizeof line, "  %-7s  %14.4e   %11.4e   %6.3f   %12.4e\n", names[i],
                    s.error_norm_over_n_rad[i], paper, s.error_norm_over_n_rad[i] / paper, s.max_abs_error_rad[i]);
    } else {
      std::snprintf(line, sizeof line, "  %-7s  %14.4e   %11s   %6s   %12.4e\n", names[i], s.error_norm_over_n_rad[i],
                    "-", "-", s.max_abs_error_rad[i]);
    }
    out << line;
  }
  std::snprintf(line, sizeof line, "  max tip error %.3e m, soil cut %.4f m^3, heap allocations in loop %llu\n",
                s.max_tip_error_m, s.soil_volume_m3, static_cast<unsigned long long>(s.heap_allocations_in_loop));
  out << line;
  if (s.paper_error_norm_over_n_rad) {
    out << "  meets the paper's table: " << (meets_paper_table(s) ? "yes" : "NO")
        << (s.samples == 0 ? " (no sample was computed)" : "") << '\n';
  }
}

}  // namespace excavator::tools
