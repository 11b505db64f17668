# The controller firmware (docs/ARCHITECTURE.md). It stands on hal/io, the ports, and nothing
# else of the HAL.
#
# excavator_firmware: pure computation, no OS calls, no heap after initialisation. The same
# library runs in the simulation, behind the HAL on the bus, and on the ARM target
# (tests/architecture checks that its object code calls nothing but libm).
add_library(excavator_firmware STATIC
  model/configuration_trig.cpp
  model/kinematics.cpp
  model/inverse_kinematics.cpp
  model/dynamics.cpp
  model/positive_definite_solve.cpp
  model/hydraulic_cylinders.cpp
  model/soil_reaction.cpp
  model/force_sensor_frame.cpp
  control/gain_design.cpp
  control/desired_trajectory.cpp
  control/digging_controller.cpp
  control/dig_task.cpp
  control/first_order_lag.cpp
  control/sampled_data_design.cpp
  control/lag_compensator.cpp
  control/velocity_observer.cpp
  control/robust_dig_law.cpp
  control/operator_assist.cpp
  control/taught_trajectory.cpp
  config/dig_configuration.cpp
  app/latency_histogram.cpp
  app/dig_controller_app.cpp
  app/control_loop.cpp
)
# BUILD_INTERFACE: installed, the headers are found where cmake/ExcavatorInstall.cmake puts them.
target_include_directories(excavator_firmware PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# Eigen must never allocate behind the firmware's back; fixed-size types only, and no
# vectorisation assumptions that differ between x86-64, armhf and aarch64.
target_compile_definitions(excavator_firmware PUBLIC EIGEN_MPL2_ONLY)
target_link_libraries(excavator_firmware PUBLIC excavator_hal_io Eigen3::Eigen)
excavator_target_defaults(excavator_firmware)

# The configuration file: config/default.toml, embedded so every program carries its defaults
# (re-embedded on change), overlaid with the user's TOML and validated. Start-up code.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/default.toml)
file(READ ${PROJECT_SOURCE_DIR}/config/default.toml EXCAVATOR_DEFAULT_TOML)
configure_file(config/default_configuration.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_configuration.cpp @ONLY)

find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
# toml++ as the loaders link it: Debian's shared library, or, in the sanitized and fuzzing
# builds, its header-only form compiled into the loader, so that the parser is instrumented
# too (the shared library is not).
add_library(excavator_tomlplusplus INTERFACE)
if(EXCAVATOR_SANITIZE OR EXCAVATOR_FUZZ)
  target_include_directories(excavator_tomlplusplus SYSTEM INTERFACE ${TOMLPLUSPLUS_INCLUDE_DIRS})
  target_compile_definitions(excavator_tomlplusplus INTERFACE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(excavator_tomlplusplus INTERFACE PkgConfig::TOMLPLUSPLUS)
endif()

add_library(excavator_config_file STATIC config/config_file.cpp config/config_text_limits.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/default_configuration.cpp)
target_link_libraries(excavator_config_file PUBLIC excavator_firmware PRIVATE excavator_tomlplusplus)
excavator_target_defaults(excavator_config_file)

# What every program's main() stands on (the controller's here, the plant's and the tools'
# above): command line, --help/--version and exit codes, dig options, the stroke plan at
# start-up, opening the bus, result files. Start-up and shut-down code: allocates, throws.
set(version_source ${CMAKE_CURRENT_BINARY_DIR}/build_version.cpp)
add_custom_target(excavator_build_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${version_source}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/ExcavatorVersion.cmake
  BYPRODUCTS ${version_source}
  COMMENT "Recording the project version and git revision"
  VERBATIM)
add_library(excavator_program_support STATIC
  program/bus_setup.cpp
  program/command_line.cpp
  program/controller_assembly.cpp
  program/controller_log_file.cpp
  program/csv_file.cpp
  program/dig_options.cpp
  program/dig_rehearsal.cpp
  program/json_reader.cpp
  program/link_counters_json.cpp
  program/json_writer.cpp
  program/loop_statistics_json.cpp
  program/program_main.cpp
  program/stroke_plan.cpp
  ${version_source})
add_dependencies(excavator_program_support excavator_build_version)
target_link_libraries(excavator_program_support PUBLIC excavator_firmware excavator_config_file excavator_can
                      excavator_hal_link)
excavator_target_defaults(excavator_program_support)

add_subdirectory(linux)
