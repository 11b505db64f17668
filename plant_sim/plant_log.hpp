#pragma once
/// The plant's record of every subinterval it produced: the true state the sensors sampled.
/// Storage is the caller's (allocated at start-up); a full log counts what it drops.
#include <cstddef>
#include <cstdint>
#include <span>

#include "plant_sim/excavator_plant.hpp"

namespace excavator::plant {

struct PlantStepRecord {
  std::uint64_t step = 0;    ///< subinterval index (0 = the initial state)
  std::int64_t time_ns = 0;  ///< loop clock when these sensors were published (lockstep: steps x subinterval)
  bool locked = false;
  MachineState state;
  PlaneVector tip_m = PlaneVector::Zero();
  model::SoilReaction soil;
  JointVector applied_torque_Nm = JointVector::Zero();
  CylinderForces applied_force_N = CylinderForces::Zero();
  double soil_volume_m3 = 0.0;
  double bucket_mass_kg = 0.0;
};

class PlantLog {
 public:
  explicit PlantLog(std::span<PlantStepRecord> storage) : storage_(storage) {}
  void append(const ExcavatorPlant& plant, std::int64_t time_ns) {
    if (size_ >= storage_.size()) {
      ++dropped_;
      return;
    }
    PlantStepRecord& r = storage_[size_++];
    r.step = plant.steps();
    r.time_ns = time_ns;
    r.locked = plant.locked();
    r.state = plant.state();
    r.tip_m = plant.tip_m();
    r.soil = plant.soil_reaction();
    r.applied_torque_Nm = plant.applied_torque_Nm();
    r.applied_force_N = plant.applied_force_N();
    r.soil_volume_m3 = plant.cut().volume_m3;
    r.bucket_mass_kg = plant.bucket_mass_kg();
  }
  std::span<const PlantStepRecord> records() const { return storage_.first(size_); }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::span<PlantStepRecord> storage_;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace excavator::plant
