# The sanitized suite (docs/RELIABILITY.md, "Sanitizers"): the debug-sanitize preset
# (AddressSanitizer + UndefinedBehaviorSanitizer, any report fatal) configured and built at
# test time into <build>/sanitize, kept between runs so that a later run rebuilds only what
# changed, and its unit and scenario suites run there as `ctest --preset debug-sanitize`
# would (the selection is the test preset's, CMakePresets.json). Like the cross tests
# (tests/cross), a sub-build from the source tree: the preset's -B is replaced, so the test
# never touches the preset's own build-asan/.
#
# Cost on the project's 2-core machine (docs/RELIABILITY.md has the measurement): the build
# from scratch dominates; the suite itself runs in a few minutes.
if(EXCAVATOR_SANITIZE OR EXCAVATOR_FUZZ)
  return()  # already an instrumented build: its own ctest is the suite
endif()
option(EXCAVATOR_SANITIZE_TEST "Build the debug-sanitize preset and run its suite (ctest -L sanitize)" ON)
if(NOT EXCAVATOR_SANITIZE_TEST)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/ExcavatorTestPreset.cmake)
excavator_test_preset_arguments(debug-sanitize sanitize_suite_args)
set(EXCAVATOR_SANITIZE_TEST_JOBS 2 CACHE STRING "Parallel jobs of the sanitized sub-build")

set(sanitize_build "${CMAKE_BINARY_DIR}/sanitize")
add_test(NAME sanitize_build
  COMMAND sh -c "\"$0\" --preset debug-sanitize -B \"$1\" && \"$0\" --build \"$1\" -j ${EXCAVATOR_SANITIZE_TEST_JOBS}"
          "${CMAKE_COMMAND}" "${sanitize_build}"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
# RUN_SERIAL: the build and the suite take both cores for minutes (the real-time HIL tests
# would miss deadlines for reasons of their own).
set_tests_properties(sanitize_build PROPERTIES
  LABELS sanitize TIMEOUT 3600 RUN_SERIAL TRUE FIXTURES_SETUP sanitized_build)

add_test(NAME sanitize_suite COMMAND "${CMAKE_CTEST_COMMAND}" --test-dir "${sanitize_build}" ${sanitize_suite_args})
set_tests_properties(sanitize_suite PROPERTIES
  LABELS sanitize TIMEOUT 3600 RUN_SERIAL TRUE FIXTURES_REQUIRED sanitized_build)
