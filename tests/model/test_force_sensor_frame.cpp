// The bucket force sensor's frame: base-frame tip force ↔ sensor (F_t, F_n) at bucket angle θ234,
// with the resistance axis opposite the cutting direction θ234 − offset (0.5 rad by default).
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

#include "firmware/config/dig_configuration.hpp"
#include "firmware/model/force_sensor_frame.hpp"
#include "tests/model/reference_excavator.hpp"

namespace excavator::model {
namespace {

using testing::reference_configuration;
using testing::reference_excavator;

TEST(ForceSensorFrame, CuttingDirectionIsTheBucketLineTurnedBackByTheOffset) {
  const double offset = reference_excavator().bucket_attack_offset_rad;
  ASSERT_EQ(offset, 0.5);  // config/default.toml's design value
  const PlaneVector d = bucket_cutting_direction(-2.2, offset);
  EXPECT_NEAR(d.x(), std::cos(-2.7), 1e-15);
  EXPECT_NEAR(d.y(), std::sin(-2.7), 1e-15);
}

TEST(ForceSensorFrame, TipForceToSensorAndBackIsTheIdentity) {
  const double offset = reference_excavator().bucket_attack_offset_rad;
  for (const double bucket_angle : {-3.9, -2.6, -1.0, 0.0, 0.7, 2.9}) {
    for (const PlaneVector& f : {PlaneVector(1.2e4, -3.0e3), PlaneVector(-500.0, 8.0e4), PlaneVector(0.0, -1.0)}) {
      const SensorForce s = tip_force_to_sensor(f, bucket_angle, offset);
      // A rotation: the magnitude is kept.
      EXPECT_NEAR(std::hypot(s.tangential_N, s.normal_N), f.norm(), 1e-9 * f.norm());
      const PlaneVector back = sensor_to_tip_force(s, bucket_angle, offset);
      EXPECT_LT((back - f).norm(), 1e-9 * f.norm())
          << "θ234 = " << bucket_angle << ": " << f.transpose() << " came back as " << back.transpose();
    }
  }
}

TEST(ForceSensorFrame, SensorAlignedWithTheDigReadsEquationThreesComponents) {
  // When the soil's digging direction is the bucket's cutting direction (the planned stroke),
  // the sensor reads F_t = F·cos 0.1 and F_n = −F·sin 0.1 directly.
  const double offset = reference_excavator().bucket_attack_offset_rad;
  const SoilProfile soil = config::plant_soil(reference_configuration().soil, config::Scenario::homogeneous);
  const BucketCapacity bucket{1.0, 0.9};
  SoilCutState cut;
  cut.started = true;
  cut.dragged_m = 0.4;
  cut.volume_m3 = 0.1;
  cut.mass_kg = 180.0;
  const double bucket_angle = -2.4;
  const SoilReaction r =
      soil_reaction(soil, bucket, 9.81, cut, PlaneVector(5.2, -1.75), bucket_cutting_direction(bucket_angle, offset));
  ASSERT_GT(r.load_N, 0.0);
  const SensorForce s = tip_force_to_sensor(r.force_on_tip_N, bucket_angle, offset);
  EXPECT_NEAR(s.tangential_N, r.load_N * std::cos(0.1), 1e-9 * r.load_N);
  EXPECT_NEAR(s.normal_N, -r.load_N * std::sin(0.1), 1e-9 * r.load_N);
}

TEST(ForceSensorFrame, HandComputedForALevelCut) {
  // θ234 = π + 0.5 → cutting direction −x (towards the machine): the resistance axis is +x,
  // its normal +z. A tip force (1000, −200) N reads F_t = 1000, F_n = −200.
  const double offset = 0.5;
  const SensorForce s = tip_force_to_sensor(PlaneVector(1000.0, -200.0), std::numbers::pi + offset, offset);
  EXPECT_NEAR(s.tangential_N, 1000.0, 1e-9);
  EXPECT_NEAR(s.normal_N, -200.0, 1e-9);
}

}  // namespace
}  // namespace excavator::model
