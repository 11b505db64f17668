// Along the default digs the machine stays inside what it physically can do: every joint inside
// its limits, every cylinder force inside what 350 bar on its bore or annulus gives, and the soil
// in the bucket between empty and the bucket's 0.9 m³. Limits are the reference machine's numbers, typed in.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

#include "tests/scenarios/simulated_dig.hpp"

namespace excavator::scenario_tests {
namespace {

using model::JointVector;

struct Range {
  double lower, upper;
};
constexpr Range kJointLimits_rad[3] = {{-1.0, 1.0}, {-2.7, -0.4}, {-2.8, 0.5}};

constexpr double kSystemPressure_Pa = 350e5;
constexpr double kBucketVolume_m3 = 0.9;
constexpr double kBucketMass_kg = 432.0;
constexpr double kSiltyClayDensity_kg_m3 = 1800.0;
constexpr double kLowerLayerDensity_kg_m3 = 1900.0;

double disc_area_m2(double diameter_m) { return std::numbers::pi / 4.0 * diameter_m * diameter_m; }

struct CylinderLimit {
  double push_N, pull_N;
};

// Push on the piston side, pull on the annulus side: boom 2 × Ø120/Ø85, arm Ø140/Ø100, bucket Ø120/Ø85.
CylinderLimit cylinder_limit(int cylinder) {
  const double count[3] = {2.0, 1.0, 1.0};
  const double bore_m[3] = {0.120, 0.140, 0.120};
  const double rod_m[3] = {0.085, 0.100, 0.085};
  const auto i = static_cast<std::size_t>(cylinder);
  return {count[i] * kSystemPressure_Pa * disc_area_m2(bore_m[i]),
          count[i] * kSystemPressure_Pa * (disc_area_m2(bore_m[i]) - disc_area_m2(rod_m[i]))};
}

class PhysicalLimits : public ::testing::TestWithParam<DigCase> {
 protected:
  void SetUp() override { run_ = run_default_dig(GetParam()); }
  tools::SimulationRun run_;
};

TEST_P(PhysicalLimits, EveryJointStaysInsideItsLimitsPlannedAndActual) {
  const char* joints[] = {"theta2", "theta3", "theta4"};
  for (std::size_t k = 0; k < run_.rows.size(); ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    for (int i = 0; i < 3; ++i) {
      const Range limit = kJointLimits_rad[i];
      EXPECT_TRUE(r.theta_rad(i) > limit.lower && r.theta_rad(i) < limit.upper)
          << "row " << k << ": " << joints[i] << " = " << r.theta_rad(i) << " rad outside [" << limit.lower << ", "
          << limit.upper << "]";
      EXPECT_TRUE(r.theta_d_rad(i) > limit.lower && r.theta_d_rad(i) < limit.upper)
          << "row " << k << ": " << joints[i] << "_d = " << r.theta_d_rad(i) << " rad outside [" << limit.lower << ", "
          << limit.upper << "]";
    }
  }
  EXPECT_EQ(run_.end_stop_hits, 0U) << "subintervals in which the plant held a joint on an end stop";
}

TEST_P(PhysicalLimits, EveryCylinderForceStaysInsideItsPressureLimit) {
  const char* cylinders[] = {"boom", "arm", "bucket"};
  for (std::size_t k = 0; k < run_.rows.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const CylinderLimit limit = cylinder_limit(i);
      const double f = run_.rows[k].cylinder_force_N(i);
      EXPECT_TRUE(f <= limit.push_N && f >= -limit.pull_N)
          << "row " << k << ": " << cylinders[i] << " force " << f << " N outside [" << -limit.pull_N << ", "
          << limit.push_N << "] N";
    }
  }
  // The plant saturates what it applies, so the applied forces alone cannot show a command beyond
  // the limits; the controller's own count of clamped commands can.
  EXPECT_EQ(run_.saturated_commands, 0U) << "samples whose command the controller had to clamp";
}

TEST_P(PhysicalLimits, SoilInTheBucketGrowsWithinTheBucketVolume) {
  const bool in_soil = GetParam().scenario != config::Scenario::free;
  double previous_m3 = 0.0;
  for (std::size_t k = 0; k < run_.rows.size(); ++k) {
    const tools::SampleRecord& r = run_.rows[k];
    EXPECT_GE(r.soil_volume_m3, previous_m3) << "row " << k << ": soil left the bucket during the cut";
    EXPECT_LE(r.soil_volume_m3, kBucketVolume_m3) << "row " << k;
    previous_m3 = r.soil_volume_m3;
    const double soil_mass_kg = r.bucket_mass_kg - kBucketMass_kg;
    switch (GetParam().scenario) {
      case config::Scenario::homogeneous:
        EXPECT_NEAR(soil_mass_kg, kSiltyClayDensity_kg_m3 * r.soil_volume_m3, 1e-9) << "row " << k;
        break;
      case config::Scenario::bilayered:
        EXPECT_GE(soil_mass_kg, kSiltyClayDensity_kg_m3 * r.soil_volume_m3 - 1e-9) << "row " << k;
        EXPECT_LE(soil_mass_kg, kLowerLayerDensity_kg_m3 * r.soil_volume_m3 + 1e-9) << "row " << k;
        break;
      case config::Scenario::free: EXPECT_EQ(soil_mass_kg, 0.0) << "row " << k; break;
    }
  }
  EXPECT_LE(run_.summary.soil_volume_m3, kBucketVolume_m3);
  if (in_soil) {
    EXPECT_GT(run_.summary.soil_volume_m3, 0.0) << "a stroke 0.30 m deep must cut soil";
  } else {
    EXPECT_EQ(run_.summary.soil_volume_m3, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(DefaultExcavator, PhysicalLimits, ::testing::ValuesIn(every_case()), DigCaseName());

TEST(BilayeredSoil, TipReachesTheStifferLayer) {
  // The bilayered case only differs from the homogeneous one if the tip really goes below the
  // 0.20 m interface (the soil surface is at z = −1.50 m).
  for (const model::CoriolisModel m : {model::CoriolisModel::full, model::CoriolisModel::neglected}) {
    const tools::SimulationRun run = run_default_dig({config::Scenario::bilayered, m});
    double deepest_z_m = 0.0;
    for (const tools::SampleRecord& r : run.rows) deepest_z_m = std::min(deepest_z_m, r.tip_m.y());
    EXPECT_LT(deepest_z_m, -1.50 - 0.20) << case_name({config::Scenario::bilayered, m});
  }
}

}  // namespace
}  // namespace excavator::scenario_tests
