# excavator-controller: the firmware as a Linux process on a CAN interface.
add_executable(excavator-controller excavator_controller.cpp)
target_link_libraries(excavator-controller PRIVATE excavator_program_support excavator_hal_link excavator_hal_os
                      excavator_allocation_counter)
excavator_target_defaults(excavator-controller)
