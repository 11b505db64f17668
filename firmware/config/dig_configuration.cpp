#include "firmware/config/dig_configuration.hpp"

#include <cmath>
#include <cstring>

namespace excavator::config {

int TimingConfig::subintervals_per_sample() const {
  return static_cast<int>(std::lround(sample_period_s / subinterval_s));
}

const char* to_string(Scenario scenario) {
  switch (scenario) {
    case Scenario::homogeneous: return "homogeneous";
    case Scenario::bilayered: return "bilayered";
    case Scenario::free: return "free";
  }
  return "unknown";
}

bool parse_scenario(const char* text, Scenario& out) {
  for (const Scenario s : {Scenario::homogeneous, Scenario::bilayered, Scenario::free}) {
    if (std::strcmp(text, to_string(s)) == 0) {
      out = s;
      return true;
    }
  }
  return false;
}

model::SoilProfile plant_soil(const SoilConfig& soil, Scenario scenario) {
  model::SoilProfile profile;
  profile.surface_z_m = soil.surface_z_m;
  profile.force_angle_rad = soil.force_angle_rad;
  profile.top = soil.silty_clay;
  profile.lower = soil.lower_layer;
  profile.interface_depth_m = soil.bilayer_interface_depth_m;
  switch (scenario) {
    case Scenario::homogeneous: profile.kind = model::SoilKind::homogeneous; break;
    case Scenario::bilayered: profile.kind = model::SoilKind::bilayered; break;
    case Scenario::free: profile.kind = model::SoilKind::none; break;
  }
  return profile;
}

model::SoilProfile expected_soil(const DigConfiguration& config, Scenario scenario) {
  model::SoilProfile profile = plant_soil(config.soil, Scenario::homogeneous);
  if (scenario == Scenario::free || config.controller.expected_soil == ExpectedSoil::none) {
    profile.kind = model::SoilKind::none;
  }
  return profile;
}

bool controller_settings(const ControllerConfig& config, control::ControllerSettings& out) {
  const control::GainDesign design = control::design_pd_gains(config.transient);
  if (design.status != control::GainDesignStatus::ok) return false;
  out.gains.kp_1_s2.setConstant(design.gains.kp_1_s2);
  out.gains.kv_1_s.setConstant(design.gains.kv_1_s);
  out.gains.kf = config.force_gain_kf;
  out.coriolis = config.reduced_model ? model::CoriolisModel::neglected : model::CoriolisModel::full;
  out.law = config.law;
  out.robust = config.robust;
  return true;
}

}  // namespace excavator::config
