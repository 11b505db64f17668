# Test doubles of the ports and the controller rig that the port-level tests share
# (tests/app, tests/hal_link, tests/plant).
#
# excavator_test_ports: a fake LoopClock and PlantTicker, scripted ControllerIo and PlantIo,
# and the call trace they share. Stands on hal/io alone, like the code it stands in for.
add_library(excavator_test_ports STATIC
  port_trace.cpp
  fake_loop_clock.cpp
  fake_plant_ticker.cpp
  scripted_controller_io.cpp
  scripted_plant_io.cpp)
target_link_libraries(excavator_test_ports PUBLIC excavator_hal_io)
excavator_target_defaults(excavator_test_ports)

# excavator_test_controller_rig: the firmware built from the default configuration, as
# excavator-controller builds it, for a test to drive.
add_library(excavator_test_controller_rig STATIC controller_rig.cpp)
target_link_libraries(excavator_test_controller_rig PUBLIC excavator_test_ports excavator_firmware
                      excavator_config_file)
excavator_target_defaults(excavator_test_controller_rig)
