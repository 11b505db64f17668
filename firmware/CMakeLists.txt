# The controller firmware: pure computation, no OS calls, no heap after initialisation.
# The same library runs in the simulation, behind the HAL on the bus, and on the ARM target.
add_library(excavator_firmware STATIC
  model/kinematics.cpp
  model/inverse_kinematics.cpp
  model/dynamics.cpp
  model/hydraulic_cylinders.cpp
  model/soil_reaction.cpp
  model/force_sensor_frame.cpp
  control/gain_design.cpp
  control/desired_trajectory.cpp
  control/digging_controller.cpp
  control/dig_task.cpp
  config/dig_configuration.cpp
  app/controller_state.cpp
  app/latency_histogram.cpp
  app/dig_controller_app.cpp
  app/control_loop.cpp
)
target_include_directories(excavator_firmware PUBLIC ${PROJECT_SOURCE_DIR})
# Eigen must never allocate behind the firmware's back; fixed-size types only, and no
# vectorisation assumptions that differ between x86-64, armhf and aarch64.
target_compile_definitions(excavator_firmware PUBLIC EIGEN_MPL2_ONLY)
target_link_libraries(excavator_firmware PUBLIC Eigen3::Eigen)
excavator_target_defaults(excavator_firmware)
