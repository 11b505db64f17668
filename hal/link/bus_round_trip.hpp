#pragma once
/// What the bus does to the values it carries, without a bus: sensor readings and commands
/// packed and unpacked with the codec generated from hal/excavator.dbc (its scale, rounding
/// and limits). The in-process simulation (excavator-sim) passes its data through these, so
/// that it computes exactly what the controller and the plant compute over the bus in
/// lockstep (the HIL tests compare the two to 1e-9 rad).
///
/// A value the DBC cannot carry is handled as on the bus: the frame would not be sent, so the
/// round trip reports failure (false) and leaves the output unchanged.
#include "hal/io/joint_space.hpp"
#include "hal/io/sensor_reading.hpp"

namespace hal::link {

bool round_trip_sensors(const io::SensorReading& sensors, io::SensorReading& out);
bool round_trip_command(const io::CylinderForces& command_N, io::CylinderForces& out_N);

}  // namespace hal::link
