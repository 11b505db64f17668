# Host-side programs, the top of the tree: they may use every layer below (docs/ARCHITECTURE.md).
# Start-up code throughout: may allocate and throw.

# A dig's results, shared by the in-process simulation and the report of a run on the bus:
# trajectory.csv rows, summary.json, the table against the paper. The paper's numbers are
# common/paper_reference.toml, embedded like config/default.toml (re-embedded on change).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/paper_reference.toml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/common/paper_reference.toml EXCAVATOR_PAPER_REFERENCE_TOML)
configure_file(common/paper_reference_toml.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/paper_reference_toml.cpp @ONLY)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(excavator_tool_support STATIC common/dig_record.cpp common/dig_report.cpp common/paper_reference.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/paper_reference_toml.cpp)
target_link_libraries(excavator_tool_support PUBLIC excavator_firmware excavator_plant excavator_program_support
                      PRIVATE excavator_tomlplusplus)
excavator_target_defaults(excavator_tool_support)

add_library(excavator_simulation STATIC excavator_sim/simulation.cpp)
target_link_libraries(excavator_simulation PUBLIC excavator_plant excavator_tool_support excavator_allocation_counter
                      excavator_hal_link)
excavator_target_defaults(excavator_simulation)

add_executable(excavator-sim excavator_sim/main.cpp)
target_link_libraries(excavator-sim PRIVATE excavator_simulation excavator_config_file excavator_tool_support)
excavator_target_defaults(excavator-sim)

add_executable(excavator-gains excavator_gains/main.cpp)
target_link_libraries(excavator-gains PRIVATE excavator_firmware excavator_program_support)
excavator_target_defaults(excavator-gains)

# The age of the readings behind a real-time run's commands, a library of its own for its unit test.
add_library(excavator_sensor_set_latency STATIC hil/sensor_set_latency.cpp)
target_link_libraries(excavator_sensor_set_latency PUBLIC excavator_firmware excavator_plant_log_file)
excavator_target_defaults(excavator_sensor_set_latency)

add_executable(excavator-hil-report hil/excavator_hil_report.cpp)
target_link_libraries(excavator-hil-report PRIVATE excavator_tool_support excavator_plant_log_file
                      excavator_config_file excavator_sensor_set_latency)
excavator_target_defaults(excavator-hil-report)

# The machine-time stamping of lockstep logs, a library of its own for its unit test.
add_library(excavator_lockstep_timeline STATIC bus_recorder/lockstep_timeline.cpp)
target_link_libraries(excavator_lockstep_timeline PUBLIC excavator_can excavator_protocol)
excavator_target_defaults(excavator_lockstep_timeline)

add_executable(excavator-bus-recorder bus_recorder/main.cpp)
target_link_libraries(excavator-bus-recorder PRIVATE excavator_program_support excavator_hal_os
                      excavator_lockstep_timeline)
excavator_target_defaults(excavator-bus-recorder)

# excavator-trace: reads candump logs with the DBC (decode, frames, stats, log, cut, diff) and
# replays them into a node (replay); the one program scripts and tests use instead of parsing
# logs themselves.
add_executable(excavator-trace
  excavator_trace/main.cpp
  excavator_trace/decode_command.cpp
  excavator_trace/bus_monitor.cpp
  excavator_trace/diff_command.cpp
  excavator_trace/frame_analysis.cpp
  excavator_trace/frames_command.cpp
  excavator_trace/id_selection.cpp
  excavator_trace/message_catalogue.cpp
  excavator_trace/monitor_command.cpp
  excavator_trace/replay_clock.cpp
  excavator_trace/replay_command.cpp
  excavator_trace/replay_nodes.cpp
  excavator_trace/replay_script.cpp
  excavator_trace/signal_selection.cpp
  excavator_trace/stats_command.cpp
  excavator_trace/trace_reader.cpp
  excavator_trace/trace_statistics.cpp
  excavator_trace/trace_text.cpp
  excavator_trace/wire_bits.cpp)
# replay runs the real nodes: the firmware (excavator_firmware through the program support),
# the plant, and their links; monitor reads SocketCAN (excavator_can) on the OS clock and stop
# signals (excavator_hal_os).
target_link_libraries(excavator-trace PRIVATE excavator_program_support excavator_protocol excavator_can
                      excavator_plant excavator_hal_link excavator_hal_os)
excavator_target_defaults(excavator-trace)

# Teach and repeat: excavator-teleop and excavator-teach (docs/TEACH_AND_REPEAT.md).
add_subdirectory(teleop)
