# Teach and repeat (docs/TEACH_AND_REPEAT.md): excavator-teleop, the operator assist on the bus in
# place of the controller, and excavator-teach, the taught plan from the teach's bus log.
# Start-up code: may allocate and throw; the loop is the firmware's.
add_library(excavator_teleop STATIC operator_script.cpp teleop_app.cpp keyboard_joystick.cpp)
target_link_libraries(excavator_teleop PUBLIC excavator_firmware PRIVATE Threads::Threads)
excavator_target_defaults(excavator_teleop)

add_executable(excavator-teleop main.cpp)
target_link_libraries(excavator-teleop PRIVATE excavator_teleop excavator_program_support excavator_hal_link
                      excavator_hal_os excavator_plant excavator_config_file)
excavator_target_defaults(excavator-teleop)

# The taught plan, a library of its own for its unit tests; the log through excavator-trace's
# reader of the one candump parser (hal/can/candump_log).
add_library(excavator_taught_plan STATIC taught_plan.cpp ../excavator_trace/trace_reader.cpp)
target_link_libraries(excavator_taught_plan PUBLIC excavator_program_support excavator_protocol excavator_can)
excavator_target_defaults(excavator_taught_plan)

add_executable(excavator-teach teach_main.cpp)
target_link_libraries(excavator-teach PRIVATE excavator_taught_plan excavator_config_file)
excavator_target_defaults(excavator-teach)
