#pragma once
/// The bucket force sensor reports the soil force in a frame fixed to the bucket: its
/// resistance axis points opposite the bucket's cutting direction, the direction at angle
/// θ234 − axis_offset_rad (the bucket line turned back by the mounting offset). On the planned stroke the bucket angle is the
/// path tangent plus the attack offset, so with axis_offset_rad = attack offset the sensor's
/// (F_t, F_n) are exactly Eq. (3)'s components. The controller turns them back into a base-frame
/// force with its measured θ234. O(1), no allocation.
#include "firmware/model/configuration_trig.hpp"
#include "firmware/model/soil_reaction.hpp"
#include "hal/io/sensor_reading.hpp"

namespace excavator::model {

using hal::io::SensorForce;

/// Unit vector of the bucket's cutting direction at bucket angle θ234.
[[nodiscard]] PlaneVector bucket_cutting_direction(double bucket_angle_rad, double axis_offset_rad);

/// The same from a configuration's link angles and the machine's attack offset
/// (`geometry.attack_offset_*`, the sensor's axis offset on the default machine), by the
/// angle-difference identity: within a few units in the last place of the direct call.
[[nodiscard]] PlaneVector bucket_cutting_direction(const LinkAngleTrig& link, const GeometryTrig& geometry);

[[nodiscard]] SensorForce tip_force_to_sensor(const PlaneVector& force_on_tip_N, double bucket_angle_rad,
                                              double axis_offset_rad);

/// The same for a cutting direction already computed (bucket_cutting_direction()): bit for bit
/// the result from the angle it was computed from.
[[nodiscard]] SensorForce tip_force_to_sensor(const PlaneVector& force_on_tip_N, const PlaneVector& cutting_direction);

[[nodiscard]] PlaneVector sensor_to_tip_force(const SensorForce& sensor, double bucket_angle_rad,
                                              double axis_offset_rad);

/// The same for a cutting direction already computed.
[[nodiscard]] PlaneVector sensor_to_tip_force(const SensorForce& sensor, const PlaneVector& cutting_direction);

}  // namespace excavator::model
