// The DBC's resolutions and limits against what the controller needs and what the configured machine
// (config/default.toml) can produce: a protocol that clamps a real joint angle or a real
// cylinder force would turn normal operation into faults.
#include <cmath>
#include <gtest/gtest.h>
#include <optional>

#include "firmware/config/config_file.hpp"
#include "firmware/model/hydraulic_cylinders.hpp"
#include "hal/protocol/excavator_messages.hpp"

namespace {

using hal::protocol::BucketForce;
using hal::protocol::CylinderCommand;
using hal::protocol::EncoderBoomArm;
using hal::protocol::EncoderBucket;
using hal::protocol::SignalInfo;

// Index of each joint's encoder signal: theta2 and theta3 in EncoderBoomArm, theta4 alone.
const SignalInfo& encoder_signal(int joint) {
  return joint < 2 ? EncoderBoomArm::kSignals[static_cast<std::size_t>(joint)] : EncoderBucket::kSignals[0];
}

TEST(ProtocolFitsMachine, ResolutionsAndRangesCarryEveryRealValue) {
  for (int joint = 0; joint < 3; ++joint) {
    EXPECT_LE(encoder_signal(joint).scale, 1e-5) << encoder_signal(joint).name;
  }
  for (const SignalInfo& force : BucketForce::kSignals) {
    EXPECT_LE(force.scale, 10.0) << force.name;
    EXPECT_LE(force.minimum, -500e3) << force.name;
    EXPECT_GE(force.maximum, 500e3) << force.name;
  }
}

TEST(ProtocolFitsMachine, EncoderLimitsEncloseTheJointLimitsWithMargin) {
  // The plant stops each joint at its limit; the bus must carry that angle and a margin for an
  // encoder that reads slightly beyond it, or normal digging near a stop would be a fault.
  constexpr double kMargin_rad = 0.1;
  const auto configuration = excavator::config::load_dig_configuration(std::nullopt);
  for (const auto* model : {&configuration.nominal, &configuration.plant.model}) {
    for (int joint = 0; joint < 3; ++joint) {
      const SignalInfo& signal = encoder_signal(joint);
      EXPECT_LE(signal.minimum, model->joint_limits.lower_rad(joint) - kMargin_rad) << signal.name;
      EXPECT_GE(signal.maximum, model->joint_limits.upper_rad(joint) + kMargin_rad) << signal.name;
    }
  }
}

TEST(ProtocolFitsMachine, CommandLimitsEncloseTheCylinderForceLimits) {
  // The controller saturates its command at the cylinders' pressure limits; those must fit the
  // DBC limits so that pack() never has to clamp (a clamped frame is not sent).
  const auto configuration = excavator::config::load_dig_configuration(std::nullopt);
  const auto limits = excavator::model::cylinder_force_limits(configuration.nominal.hydraulics);
  for (std::size_t cylinder = 0; cylinder < 3; ++cylinder) {
    const SignalInfo& signal = CylinderCommand::kSignals[cylinder];
    const auto index = static_cast<Eigen::Index>(cylinder);
    EXPECT_GE(signal.maximum, limits.push_N(index)) << signal.name;
    EXPECT_LE(signal.minimum, -limits.pull_N(index)) << signal.name;
  }
}

TEST(ProtocolFitsMachine, PhysicalSignalsHaveFieldRoomBeyondTheirLimits) {
  // A raw value beyond [min|max] must be representable in the field, or a receiver could never
  // see (and fault on) an out-of-range value: every scaled signal keeps spare codes both sides.
  auto check = [](const SignalInfo& signal) {
    const double field_min_raw = signal.is_signed ? -std::ldexp(1.0, static_cast<int>(signal.length) - 1) : 0.0;
    const double field_max_raw = signal.is_signed ? std::ldexp(1.0, static_cast<int>(signal.length) - 1) - 1.0
                                                  : std::ldexp(1.0, static_cast<int>(signal.length)) - 1.0;
    const double raw_min = std::round((signal.minimum - signal.offset) / signal.scale);
    const double raw_max = std::round((signal.maximum - signal.offset) / signal.scale);
    EXPECT_GT(raw_min, field_min_raw) << signal.name;
    EXPECT_LT(raw_max, field_max_raw) << signal.name;
  };
  for (const SignalInfo& s : CylinderCommand::kSignals) check(s);
  for (const SignalInfo& s : EncoderBoomArm::kSignals) check(s);
  for (const SignalInfo& s : EncoderBucket::kSignals) check(s);
  for (const SignalInfo& s : BucketForce::kSignals) check(s);
}

}  // namespace
