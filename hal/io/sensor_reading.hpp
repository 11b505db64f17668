#pragma once
/// One subinterval's sensor values: the joint encoders and the bucket force sensor, in
/// physical units, as the plant's sensors produce them and as the controller receives them
/// after the bus has decoded and checked every frame (hal/excavator.dbc, EncoderBoomArm,
/// EncoderBucket, BucketForce).
#include <cstdint>

#include "hal/io/joint_space.hpp"

namespace hal::io {

/// The bucket force sensor's reading in its own frame (docs/MODEL.md, "force sensor"): the
/// tangential component along the resistance axis, the normal one across it.
struct SensorForce {
  double tangential_N = 0.0;
  double normal_N = 0.0;
};

struct SensorReading {
  JointVector theta_rad = JointVector::Zero();
  SensorForce bucket_force;
  /// The plant subinterval the values were measured at; −1 means "the tick they are fed at"
  /// (in-process simulation, where every reading is fresh).
  std::int64_t source_tick = -1;
};

}  // namespace hal::io
