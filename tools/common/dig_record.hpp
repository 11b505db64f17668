#pragma once
/// One logged control sample and the summary of a whole dig: the common output of the
/// in-process simulation (excavator-sim) and of the run on the bus (tools/dig), written as
/// trajectory.csv and summary.json by dig_report.hpp.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/control/desired_trajectory.hpp"
#include "firmware/control/digging_controller.hpp"
#include "firmware/model/joint_space.hpp"
#include "plant_sim/plant_log.hpp"

namespace excavator::tools {

using model::JointVector;
using model::PlaneVector;

/// The columns of trajectory.csv, in order.
struct SampleRecord {
  double t_s = 0.0;
  JointVector theta_d_rad, dtheta_d_rad_s, ddtheta_d_rad_s2;
  JointVector theta_rad, dtheta_rad_s;
  PlaneVector tip_d_m, tip_m;
  double ft_N = 0.0, fn_N = 0.0;
  PlaneVector force_N, force_d_N;
  JointVector tau_ff_Nm, tau_Nm;
  JointVector cylinder_force_N;
  double soil_volume_m3 = 0.0;
  double bucket_mass_kg = 0.0;
  double bucket_mass_d_kg = 0.0;
};

/// The header of trajectory.csv: its columns, in the order users' scripts and tools/plot read them.
const char* trajectory_csv_header();

/// Row k of trajectory.csv, filled the same way by every program that writes one (excavator-sim
/// in one process, excavator-hil-report from the logs of a run on the bus):
///   `plan`   the plan's sample k: desired θ, θ̇, θ̈ and tip;
///   `output` what the controller computed for that sample: τ_ff and the expected force f^d;
///   `truth`  the plant's true state when that command went out, as the plant logs it
///            (plant_sim/plant_log.hpp): θ, θ̇, tip, soil reaction, applied τ and forces,
///            soil volume, bucket mass;
///   `nominal_bucket_mass_kg` the controller model's empty bucket, to which the plan's
///            expected payload is added for bucket_mass_d.
/// Copies values only (one addition), so equal inputs give bit-identical rows. Cannot fail.
SampleRecord sample_record(const control::TrajectorySample& plan, const control::ControlOutput& output,
                           const plant::PlantStepRecord& truth, double nominal_bucket_mass_kg);

struct DigSummary {
  std::string scenario;
  std::size_t samples = 0;
  double sample_period_s = 0.0;
  double subinterval_s = 0.0;
  bool reduced_model = false;
  std::array<double, 3> error_norm_over_n_rad{};
  std::optional<std::array<double, 3>> paper_error_norm_over_n_rad;
  std::array<double, 3> max_abs_error_rad{};
  double max_tip_error_m = 0.0;
  double soil_volume_m3 = 0.0;
  std::array<double, 3> max_abs_cylinder_force_N{};
  std::uint64_t heap_allocations_in_loop = 0;
};

/// ‖e_i‖₂/N = sqrt(Σ_k e_i(k)²)/N and max |e_i| over the records, the tip error, the
/// largest cylinder forces and the final soil volume.
void summarise_errors(const std::vector<SampleRecord>& rows, DigSummary& summary);

/// True when every joint's ‖e_i‖₂/N is at or below the paper's (false when there is no paper value).
bool meets_paper_table(const DigSummary& summary);

}  // namespace excavator::tools
