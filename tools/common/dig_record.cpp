#include "tools/common/dig_record.hpp"

#include <algorithm>
#include <cmath>

namespace excavator::tools {

const char* trajectory_csv_header() {
  return "t,theta2_d,theta3_d,theta4_d,dtheta2_d,dtheta3_d,dtheta4_d,ddtheta2_d,ddtheta3_d,ddtheta4_d,"
         "theta2,theta3,theta4,dtheta2,dtheta3,dtheta4,x_tip_d,z_tip_d,x_tip,z_tip,ft,fn,fx,fz,fx_d,fz_d,"
         "tau_ff2,tau_ff3,tau_ff4,tau2,tau3,tau4,f_boom,f_arm,f_bucket,soil_volume,bucket_mass,bucket_mass_d";
}

SampleRecord sample_record(const control::TrajectorySample& plan, const control::ControlOutput& output,
                           const plant::PlantStepRecord& truth, double nominal_bucket_mass_kg) {
  SampleRecord r;
  r.t_s = plan.time_s;
  r.theta_d_rad = plan.theta_rad;
  r.dtheta_d_rad_s = plan.theta_dot_rad_s;
  r.ddtheta_d_rad_s2 = plan.theta_ddot_rad_s2;
  r.theta_rad = truth.state.theta_rad;
  r.dtheta_rad_s = truth.state.theta_dot_rad_s;
  r.tip_d_m = plan.tip_m;
  r.tip_m = truth.tip_m;
  r.ft_N = truth.soil.tangential_N;
  r.fn_N = truth.soil.normal_N;
  r.force_N = truth.soil.force_on_tip_N;
  r.force_d_N = output.expected_force_on_tip_N;
  r.tau_ff_Nm = output.feedforward_torque_Nm;
  r.tau_Nm = truth.applied_torque_Nm;
  r.cylinder_force_N = truth.applied_force_N;
  r.soil_volume_m3 = truth.soil_volume_m3;
  r.bucket_mass_kg = truth.bucket_mass_kg;
  r.bucket_mass_d_kg = nominal_bucket_mass_kg + plan.expected_payload_kg;
  return r;
}

void summarise_errors(const std::vector<SampleRecord>& rows, DigSummary& summary) {
  std::array<double, 3> sum_sq{};
  summary.max_abs_error_rad = {};
  summary.max_abs_cylinder_force_N = {};
  summary.max_tip_error_m = 0.0;
  for (const SampleRecord& r : rows) {
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double e = r.theta_rad(i) - r.theta_d_rad(i);
      sum_sq[u] += e * e;
      summary.max_abs_error_rad[u] = std::max(summary.max_abs_error_rad[u], std::abs(e));
      summary.max_abs_cylinder_force_N[u] =
          std::max(summary.max_abs_cylinder_force_N[u], std::abs(r.cylinder_force_N(i)));
    }
    summary.max_tip_error_m = std::max(summary.max_tip_error_m, (r.tip_m - r.tip_d_m).norm());
  }
  const double n = static_cast<double>(rows.size());
  for (std::size_t i = 0; i < 3; ++i) summary.error_norm_over_n_rad[i] = rows.empty() ? 0.0 : std::sqrt(sum_sq[i]) / n;
  summary.samples = rows.size();
}

bool meets_paper_table(const DigSummary& summary) {
  // A run without samples has no errors to compare (‖e‖/N of nothing is not zero error).
  if (!summary.paper_error_norm_over_n_rad || summary.samples == 0) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(summary.error_norm_over_n_rad[i] <= (*summary.paper_error_norm_over_n_rad)[i])) return false;
  }
  return true;
}

}  // namespace excavator::tools
