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

PlaneVector sensor_to_tip_force(const SensorForce& sensor, double bucket_angle_rad, double axis_offset_rad) {
  const ResistanceFrame f = resistance_frame(bucket_cutting_direction(bucket_angle_rad, axis_offset_rad));
  return sensor.tangential_N * f.resistance + sensor.normal_N * f.normal;
}

}  // namespace excavator::model
