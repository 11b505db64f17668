#pragma once
/// The controller's plan as every host program builds it at start-up (excavator-sim, the two bus
/// programs, the HIL report, replay): one place for the call and for the message when it fails.
/// The plan is the stroke planned from [trajectory] (the paper's Figure 4), or, with
/// trajectory.source = "taught", the taught plan file (docs/TEACH_AND_REPEAT.md).
/// Start-up code: allocates the ~0.5 MB table on the heap, reads files, throws.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/control/desired_trajectory.hpp"

namespace excavator::program {

/// A configuration the firmware refuses at initialisation (e.g. an unreachable plan).
class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The header line of a taught plan file (CSV, comma separated, one row per control sample
/// k = 0..N at t_s = k · timing.sample_period_s; lines starting with '#' are comments). Written
/// by excavator-teach, read by load_taught_plan(); docs/TEACH_AND_REPEAT.md has every column.
inline constexpr std::string_view kTaughtPlanHeader =
    "t_s,theta2_rad,theta3_rad,theta4_rad,theta2_dot_rad_s,theta3_dot_rad_s,theta4_dot_rad_s,"
    "theta2_ddot_rad_s2,theta3_ddot_rad_s2,theta4_ddot_rad_s2,force_x_N,force_z_N,soil_volume_m3,payload_kg";

/// The plan of `scenario`: planned on the nominal model, or the taught plan file when
/// trajectory.source = "taught" (the scenario then only names the plant's soil). Throws
/// SetupError: for a planned stroke naming the failed sample, the joint and the keys to check;
/// for a taught plan as load_taught_plan() does.
[[nodiscard]] std::unique_ptr<control::DesiredTrajectory> plan_stroke(const config::DigConfiguration& config,
                                                                      config::Scenario scenario);

/// Reads a taught plan file and checks it against `config` (its period must be
/// timing.sample_period_s, its poses within the nominal joint limits, every value finite, at most
/// kMaxTrajectorySamples rows). Throws SetupError "FILE:LINE: reason" for a file that cannot be
/// read, a wrong header, a row with the wrong number of fields or a field that is not a number,
/// and any of the checks above.
[[nodiscard]] std::unique_ptr<control::DesiredTrajectory> load_taught_plan(const std::filesystem::path& file,
                                                                           const config::DigConfiguration& config);

}  // namespace excavator::program
