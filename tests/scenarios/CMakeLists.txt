# System tests: whole digging strokes of the default configuration (ctest -L scenario).

excavator_add_gtest(scenario_tests
  SOURCES default_dig.cpp simulated_dig.cpp paper_table_test.cpp logged_columns_test.cpp physical_limits_test.cpp
          free_motion_test.cpp determinism_test.cpp
  LIBS excavator_simulation excavator_config_file
  LABELS scenario)

# The second control law under every condition at once (config/studies/robust_combined_*), and
# the paper's law pinned to its recorded figures.
excavator_add_gtest(scenario_control_laws_test
  SOURCES default_dig.cpp simulated_dig.cpp robust_law_test.cpp paper_law_figures_test.cpp
  LIBS excavator_simulation excavator_config_file
  LABELS scenario)
target_compile_definitions(scenario_control_laws_test PRIVATE EXCAVATOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Zero heap allocations over a dig: the counter replaces operator new and malloc in this binary.
excavator_add_gtest(scenario_zero_heap_allocations_test
  SOURCES default_dig.cpp simulated_dig.cpp dig_loop.cpp zero_heap_allocations_test.cpp
  LIBS excavator_simulation excavator_config_file excavator_allocation_counter
  LABELS scenario)

# The same dig with Eigen's heap forbidden. EIGEN_RUNTIME_NO_MALLOC must be defined where the
# Eigen expressions are compiled, so the firmware and plant sources are compiled again into an
# object library of this directory with that definition (and with assertions on: Eigen reports
# a forbidden allocation through eigen_assert, which NDEBUG would silence). The sources are taken
# from the targets themselves, so a file added to the firmware is checked here without an edit.
function(excavator_absolute_sources target out_var)
  get_target_property(sources ${target} SOURCES)
  get_target_property(source_dir ${target} SOURCE_DIR)
  set(absolute "")
  foreach(source IN LISTS sources)
    if(IS_ABSOLUTE "${source}")
      list(APPEND absolute "${source}")
    else()
      list(APPEND absolute "${source_dir}/${source}")
    endif()
  endforeach()
  set(${out_var} ${absolute} PARENT_SCOPE)
endfunction()

excavator_absolute_sources(excavator_firmware firmware_sources)
excavator_absolute_sources(excavator_plant plant_sources)
get_target_property(firmware_definitions excavator_firmware INTERFACE_COMPILE_DEFINITIONS)
if(NOT firmware_definitions)
  set(firmware_definitions "")
endif()

add_library(excavator_loop_eigen_no_malloc OBJECT ${firmware_sources} ${plant_sources})
target_include_directories(excavator_loop_eigen_no_malloc PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(excavator_loop_eigen_no_malloc PUBLIC ${firmware_definitions} EIGEN_RUNTIME_NO_MALLOC)
# -UNDEBUG follows the build type's -DNDEBUG on the command line and cancels it.
target_compile_options(excavator_loop_eigen_no_malloc PUBLIC -UNDEBUG)
target_link_libraries(excavator_loop_eigen_no_malloc PUBLIC excavator_hal_io Eigen3::Eigen)
excavator_target_defaults(excavator_loop_eigen_no_malloc)

# The object library comes first on the link line, so the firmware and plant symbols resolve to
# the checked objects; excavator_config_file (start-up only) still brings its own archive along.
excavator_add_gtest(scenario_eigen_no_malloc_test
  SOURCES default_dig.cpp dig_loop.cpp eigen_no_malloc_test.cpp
  LIBS excavator_loop_eigen_no_malloc excavator_config_file
  LABELS scenario)
