#pragma once
/// The "true" hydraulic excavator and its soil: what the controller's commands act on.
///
/// Its parameters are its own copy (PlantConfig::model), so it can differ from the controller's
/// nominal model; so can its soil (PlantConfig::soil, when set, replaces the layers of the
/// profile it is given). Per subinterval (0.001 s) it integrates Eq. (2) with classical RK4:
///     D(θ)·θ̈ + C(θ, θ̇)·θ̇ + G(θ) + β·θ̇ = Γ(θ)·F + Jᵀ(θ)·f_soil
/// with the cylinder forces F saturated at their pressure limits and either equal to the held
/// command (ideal actuator, as in the paper) or lagging it through a first-order pressure loop.
/// The soil force f_soil (Eq. (3)) and the soil mass in the bucket are evaluated at the start of
/// each subinterval and held through it; the cut advances with the tip at its end. Joint limits
/// are end stops (a joint reaching one stops dead there). Sensors: encoders quantised to
/// `encoder_resolution_rev`, a bucket force sensor with optional Gaussian noise.
///
/// Deterministic: the same configuration and commands give the same states bit for bit
/// (the noise is a seeded std::mt19937). step() does not allocate.
///
/// Cost: each RK4 stage computes the sines and cosines of its configuration once and shares
/// them between Γ, Jᵀ, D, C and G (configuration_trig.hpp); the pose a step ends at keeps its
/// table, tip and cutting direction for the soil, the force sensor and the next step's first
/// stage, and the command is saturated once when it is set.
#include <cstdint>
#include <random>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/dynamics.hpp"
#include "firmware/model/force_sensor_frame.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"
#include "hal/io/sensor_reading.hpp"

namespace excavator::plant {

using model::CylinderForces;
using model::JointVector;
using model::PlaneVector;

struct MachineState {
  JointVector theta_rad = JointVector::Zero();
  JointVector theta_dot_rad_s = JointVector::Zero();
  CylinderForces actuator_force_N = CylinderForces::Zero();  ///< the lagged force (first_order)
};

class ExcavatorPlant {
 public:
  /// Starts at rest at `initial_theta_rad`, bucket empty, command zero.
  ExcavatorPlant(const config::PlantConfig& config, const model::SoilProfile& soil, double subinterval_s,
                 const JointVector& initial_theta_rad);

  /// The cylinder force set-points, held until the next call (zero-order hold).
  void set_command(const CylinderForces& command_N);

  /// Closes the load-holding valves: the cylinders lock and every joint stops where it is.
  /// Used when commands stop arriving; `unlock()` reopens them.
  void lock() {
    locked_ = true;
    state_.theta_dot_rad_s.setZero();
  }
  void unlock() { locked_ = false; }
  bool locked() const { return locked_; }

  /// Advances one subinterval.
  void step();

  /// What the machine's sensors report now, before any bus encoding (source_tick unset).
  hal::io::SensorReading sensors();

  const MachineState& state() const { return state_; }
  double time_s() const { return static_cast<double>(steps_) * subinterval_s_; }
  std::uint64_t steps() const { return steps_; }
  PlaneVector tip_m() const { return tip_m_; }
  /// The soil reaction acting now (through the coming subinterval).
  const model::SoilReaction& soil_reaction() const { return reaction_; }
  const model::SoilCutState& cut() const { return cut_; }
  double bucket_mass_kg() const { return config_.model.bucket.mass_kg + cut_.mass_kg; }
  /// The cylinder forces acting now (after saturation and the actuator's lag).
  CylinderForces applied_force_N() const;
  /// Γ(θ)·F, the joint torques the cylinders apply now.
  JointVector applied_torque_Nm() const;
  /// Subintervals in which a joint sat on an end stop.
  std::uint64_t end_stop_hits() const { return end_stop_hits_; }
  const model::CylinderForceLimits& force_limits() const { return limits_; }

 private:
  struct Derivative {
    JointVector theta_dot_rad_s;
    JointVector theta_ddot_rad_s2;
    CylinderForces force_rate_N_s;
  };
  /// At `s`, whose link angles' table is `link`, carrying the soil of `chain`.
  Derivative derivative(const MachineState& s, const model::LinkAngleTrig& link,
                        const model::ChainCoefficients& chain) const;
  CylinderForces force_acting(const MachineState& s) const;
  /// After every change of state_.theta_rad: the pose's table, tip and cutting direction.
  void update_pose();
  void update_soil_reaction();

  config::PlantConfig config_;
  model::SoilProfile soil_;
  model::BucketCapacity bucket_;
  model::CylinderForceLimits limits_;
  model::GeometryTrig geometry_trig_;  ///< the plant machine's constant angles
  double subinterval_s_;
  MachineState state_;
  CylinderForces saturated_command_N_ = CylinderForces::Zero();  ///< the held command, within the limits
  model::LinkAngleTrig pose_link_;                               ///< of state_.theta_rad
  PlaneVector tip_m_ = PlaneVector::Zero();                      ///< at state_.theta_rad
  PlaneVector cutting_direction_ = PlaneVector(1.0, 0.0);        ///< of the bucket at state_.theta_rad
  model::SoilCutState cut_;
  model::SoilReaction reaction_;
  bool locked_ = false;
  std::uint64_t steps_ = 0;
  std::uint64_t end_stop_hits_ = 0;
  std::mt19937 noise_rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace excavator::plant
