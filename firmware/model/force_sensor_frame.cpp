#include "firmware/model/force_sensor_frame.hpp"

#include <cmath>

namespace excavator::model {

PlaneVector bucket_cutting_direction(double bucket_angle_rad, double axis_offset_rad) {
  const double a = bucket_angle_rad - axis_offset_rad;
  return {std::cos(a), std::sin(a)};
}

SensorForce tip_force_to_sensor(const PlaneVector& force_on_tip_N, const PlaneVector& cutting_direction) {
  const ResistanceFrame f = resistance_frame(cutting_direction);
  return {force_on_tip_N.dot(f.resistance), force_on_tip_N.dot(f.normal)};
}

SensorForce tip_force_to_sensor(const PlaneVector& force_on_tip_N, double bucket_angle_rad, double axis_offset_rad) {
  return tip_force_to_sensor(force_on_tip_N, bucket_cutting_direction(bucket_angle_rad, axis_offset_rad));
}

PlaneVector bucket_cutting_direction(const LinkAngleTrig& link, const GeometryTrig& geometry) {
  const double c = link.cos(2);
  const double s = link.sin(2);
  // cos(a − b) = cos a·cos b + sin a·sin b; sin(a − b) = sin a·cos b − cos a·sin b.
  return {c * geometry.attack_offset_cos + s * geometry.attack_offset_sin,
          s * geometry.attack_offset_cos - c * geometry.attack_offset_sin};
}

PlaneVector sensor_to_tip_force(const SensorForce& sensor, const PlaneVector& cutting_direction) {
  const ResistanceFrame f = resistance_frame(cutting_direction);
  return sensor.tangential_N * f.resistance + sensor.normal_N * f.normal;
}

PlaneVector sensor_to_tip_force(const SensorForce& sensor, double bucket_angle_rad, double axis_offset_rad) {
  return sensor_to_tip_force(sensor, bucket_cutting_direction(bucket_angle_rad, axis_offset_rad));
}

}  // namespace excavator::model
