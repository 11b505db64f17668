# Host-side programs and the libraries they share (start-up code: may allocate and throw).

# config/default.toml, embedded so every program carries its defaults (re-embedded on change).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/default.toml)
file(READ ${PROJECT_SOURCE_DIR}/config/default.toml EXCAVATOR_DEFAULT_TOML)
configure_file(common/default_configuration.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_configuration.cpp @ONLY)

find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(excavator_config_file STATIC common/config_file.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_configuration.cpp)
target_link_libraries(excavator_config_file PUBLIC excavator_firmware PRIVATE PkgConfig::TOMLPLUSPLUS)
excavator_target_defaults(excavator_config_file)

add_library(excavator_tool_support STATIC common/command_line.cpp common/dig_options.cpp common/dig_record.cpp common/dig_report.cpp
            common/stroke_plan.cpp)
target_link_libraries(excavator_tool_support PUBLIC excavator_firmware)
excavator_target_defaults(excavator_tool_support)

# Replaces malloc/operator new to count allocations; pulled in by whoever calls heap_allocations().
add_library(excavator_allocation_counter STATIC common/allocation_counter.cpp)
target_include_directories(excavator_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
excavator_target_defaults(excavator_allocation_counter)

add_library(excavator_simulation STATIC excavator_sim/simulation.cpp)
target_link_libraries(excavator_simulation PUBLIC excavator_plant excavator_tool_support excavator_allocation_counter excavator_hal_link)
excavator_target_defaults(excavator_simulation)

add_executable(excavator-sim excavator_sim/main.cpp)
target_link_libraries(excavator-sim PRIVATE excavator_simulation excavator_config_file excavator_tool_support)
excavator_target_defaults(excavator-sim)

add_executable(excavator-gains excavator_gains/main.cpp)
target_link_libraries(excavator-gains PRIVATE excavator_firmware excavator_tool_support)
excavator_target_defaults(excavator-gains)

# The bus programs (controller firmware and plant simulator as processes) and their report.
add_library(excavator_hil_support STATIC hil/hil_support.cpp)
target_link_libraries(excavator_hil_support PUBLIC excavator_hal_link excavator_tool_support)
excavator_target_defaults(excavator_hil_support)

add_executable(excavator-controller ${PROJECT_SOURCE_DIR}/firmware/linux/excavator_controller.cpp)
target_link_libraries(excavator-controller PRIVATE excavator_hil_support excavator_hal_os excavator_config_file
                      excavator_allocation_counter)
excavator_target_defaults(excavator-controller)

add_executable(excavator-plant ${PROJECT_SOURCE_DIR}/plant_sim/excavator_plant_main.cpp)
target_link_libraries(excavator-plant PRIVATE excavator_hil_support excavator_hal_os excavator_config_file)
excavator_target_defaults(excavator-plant)

add_executable(excavator-hil-report hil/excavator_hil_report.cpp)
target_link_libraries(excavator-hil-report PRIVATE excavator_hil_support excavator_config_file)
excavator_target_defaults(excavator-hil-report)

add_executable(excavator-bus-recorder bus_recorder/main.cpp)
target_link_libraries(excavator-bus-recorder PRIVATE excavator_hil_support excavator_hal_os)
excavator_target_defaults(excavator-bus-recorder)
