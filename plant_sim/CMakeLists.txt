# The simulated hydraulic excavator and soil (the "true" machine of every test and HIL run),
# and excavator-plant, the simulator as a process on a CAN interface.
#
# excavator_plant: the machine and its node loop; like the firmware, no OS call and no heap in
# the loop (all I/O through the hal/io ports).
add_library(excavator_plant STATIC excavator_plant.cpp plant_node.cpp plant_node_settings.cpp sensor_faults.cpp)
target_link_libraries(excavator_plant PUBLIC excavator_firmware)
excavator_target_defaults(excavator_plant)

# The plant's log as a file (written by excavator-plant, read by excavator-hil-report).
add_library(excavator_plant_log_file STATIC plant_log_file.cpp)
target_link_libraries(excavator_plant_log_file PUBLIC excavator_plant excavator_program_support)
excavator_target_defaults(excavator_plant_log_file)

add_executable(excavator-plant excavator_plant_main.cpp)
target_link_libraries(excavator-plant PRIVATE excavator_plant_log_file excavator_program_support excavator_hal_link
                      excavator_hal_os)
excavator_target_defaults(excavator-plant)
