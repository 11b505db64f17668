# The simulated hydraulic excavator and soil (the "true" machine of every test and HIL run).
add_library(excavator_plant STATIC excavator_plant.cpp plant_node.cpp)
target_link_libraries(excavator_plant PUBLIC excavator_firmware)
excavator_target_defaults(excavator_plant)
