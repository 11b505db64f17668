#pragma once
/// Everything one digging run is configured by, as plain data. The values come from
/// config/default.toml (embedded in each program) overlaid with the user's `--config` file;
/// this header holds no default of its own, so the TOML file stays the single source.
#include <cstdint>
#include <string>

#include "firmware/control/desired_trajectory.hpp"
#include "firmware/control/digging_controller.hpp"
#include "firmware/control/gain_design.hpp"
#include "firmware/model/excavator_parameters.hpp"
#include "firmware/model/soil_reaction.hpp"

namespace excavator::config {

struct TimingConfig {
  double sample_period_s = 0.0;
  double subinterval_s = 0.0;
  /// Whole samples the start pose is held under control before the plan starts.
  int hold_before_dig_samples = 0;
  /// Whole samples the end pose is held after the plan, before the controller reports done.
  int hold_after_dig_samples = 0;
  /// The sample period in whole subintervals (validated to be an integer ≥ 1).
  [[nodiscard]] int subintervals_per_sample() const;
};

/// How the controller and the plant processes guard each other on the bus (docs/RUNTIME.md).
struct RuntimeConfig {
  /// Controller watchdog: this many consecutive subintervals without a complete set of
  /// accepted sensor frames is a sensor_timeout fault (→ safe hold).
  int sensor_timeout_subintervals = 0;
  /// Controller watchdog, the bound behind the one above: this many consecutive ticks without a
  /// complete sensor set, the ticks run late to catch up after a stall included, is a
  /// sensor_timeout too. Catch-up ticks do not count above (the peer, stalled by the same
  /// hiccup, cannot have sent anything), so a host that runs late on every tick would otherwise
  /// never time out. At least sensor_timeout_subintervals.
  int sensor_blackout_subintervals = 0;
  /// Controller supervision: at a sample, a joint reading this far from the angle it should
  /// track is a following_error fault (→ safe hold). End-to-end protection cannot see a frozen
  /// encoder whose frames keep coming; the growing difference to the plan shows it.
  double following_error_limit_rad = 0.0;
  /// Plant: this many of its subintervals without an accepted command lock the cylinders.
  int command_timeout_subintervals = 0;
  /// Lockstep: how long the controller waits for the sensor frames answering a SYNC before it
  /// counts that subinterval as missing (a dead plant is then detected in
  /// sensor_timeout_subintervals × this).
  double lockstep_reply_timeout_s = 0.0;
  /// Lockstep plant: wall time without a SYNC or command after which it locks.
  double lockstep_command_timeout_s = 0.0;
  /// Period of the status (heartbeat) frames of both processes.
  double status_period_s = 0.0;
  /// How long the controller waits for the plant at start-up before giving up.
  double plant_wait_timeout_s = 0.0;
  /// The controller rehearses the whole dig on scratch state before its loop starts, so that
  /// the first real sample pays no first-run costs (firmware/program/dig_rehearsal.hpp).
  bool rehearse_before_loop = true;
};

struct SoilConfig {
  double surface_z_m = 0.0;
  double force_angle_rad = 0.0;
  double bilayer_interface_depth_m = 0.0;
  model::SoilLayer silty_clay;
  model::SoilLayer lower_layer;
};

enum class ExpectedSoil { silty_clay, none };

/// The settling times controller.settling_time_s and excavator-gains accept: shorter than 1 ms
/// asks for gains no sampled loop can realise (and 1e-300 s gives infinite ones).
inline constexpr double kMinSettlingTime_s = 1e-3;
inline constexpr double kMaxSettlingTime_s = 1e3;

struct ControllerConfig {
  control::TransientSpec transient;
  model::JointVector force_gain_kf = model::JointVector::Zero();
  bool reduced_model = false;
  ExpectedSoil expected_soil = ExpectedSoil::silty_clay;
  control::ControlLaw law = control::ControlLaw::paper;  ///< controller.law
  control::RobustLawSettings robust;                     ///< [controller.robust]
};

enum class ActuatorKind { ideal, first_order };

/// The soil the plant really digs in, where [plant.soil.*] makes it differ from [soil.*] (the
/// soil the controller expects): cutting and filling resistance and density of each layer.
struct PlantSoilLayers {
  bool set = false;  ///< false (no overlay): the plant digs in the profile it is given, unchanged
  model::SoilLayer silty_clay;
  model::SoilLayer lower_layer;
};

struct PlantConfig {
  model::ExcavatorParameters model;  ///< the "true" machine
  ActuatorKind actuator = ActuatorKind::ideal;
  double actuator_time_constant_s = 0.0;
  double encoder_resolution_rev = 0.0;
  double force_sensor_noise_N = 0.0;
  std::uint32_t noise_seed = 0;
  PlantSoilLayers soil;  ///< set by the configuration loader ([soil.*] overlaid with [plant.soil.*])
};

/// Where the controller's plan comes from ([trajectory] source): the stroke planned from the
/// [trajectory] path keys (the paper's Figure 4), or a plan taught by an operator and recorded
/// by `excavator-teach` (docs/TEACH_AND_REPEAT.md).
enum class TrajectorySource { planned, taught };

struct TrajectoryChoice {
  TrajectorySource source = TrajectorySource::planned;
  /// trajectory.taught_plan_file; relative paths are resolved against the directory of the
  /// configuration file that sets the key. Empty unless source is taught.
  std::string taught_plan_file;
};

/// excavator-teleop's operator assist ([teleop], docs/TEACH_AND_REPEAT.md): a full joystick
/// deflection asks for the joint's maximum rate; the joint reference it integrates is held by
/// a PD of natural frequency ωn and damping ζ on the nominal model's inertia, with gravity
/// compensation.
struct TeleopConfig {
  model::JointVector max_rate_rad_s = model::JointVector::Zero();  ///< boom, arm, bucket
  double natural_frequency_rad_s = 0.0;
  double damping_ratio = 0.0;
};

struct DigConfiguration {
  TimingConfig timing;
  RuntimeConfig runtime;
  model::ExcavatorParameters nominal;  ///< the controller's model
  PlantConfig plant;
  SoilConfig soil;
  control::DiggingPathSpec trajectory;
  TrajectoryChoice trajectory_choice;
  ControllerConfig controller;
  TeleopConfig teleop;
};

/// The experiments of the paper.
enum class Scenario { homogeneous, bilayered, free };

[[nodiscard]] const char* to_string(Scenario scenario);
/// Parses "homogeneous", "bilayered" or "free"; false for anything else.
[[nodiscard]] bool parse_scenario(const char* text, Scenario& out);

/// The soil the plant digs in for a scenario.
[[nodiscard]] model::SoilProfile plant_soil(const SoilConfig& soil, Scenario scenario);
/// The soil the controller expects along its plan (the bilayer's lower layer is a surprise).
[[nodiscard]] model::SoilProfile expected_soil(const DigConfiguration& config, Scenario scenario);

/// The controller's gains from the transient specification and Kf; false if the spec is invalid.
[[nodiscard]] bool controller_settings(const ControllerConfig& config, control::ControllerSettings& out);

}  // namespace excavator::config
