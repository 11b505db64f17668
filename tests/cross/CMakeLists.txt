# The README's ARM claims, tested: the cross presets build the programs and the whole unit
# and scenario suite, the suite passes under qemu-user, the ARM excavator-sim gives the host's
# results (cross_determinism.py says how exactly, and why), and the fully static aarch64
# build runs without any target C library. Registered only where the Debian cross compiler
# and qemu-user-static are installed (tools/install-deps --cross).
#
# Each preset is configured and built at test time into its own sub-build of this build tree
# (kept between runs, so later runs rebuild only what changed), from the source tree, with
# the preset's toolchain and cache variables. aarch64 is bit-identical to the host; armhf is
# compared within the stated tolerances.
#
# Cost on the project's 2-core machine (docs/PERFORMANCE.md, "ARM targets"): the aarch64
# sub-build with the suite about 13 min from scratch, the suite under qemu about 2 min; armhf
# about the same again, which is why it is not in the default list. Add it with
# -DEXCAVATOR_CROSS_TEST_PRESETS="aarch64;armhf".
set(EXCAVATOR_CROSS_TEST_PRESETS "aarch64" CACHE STRING
    "Cross presets whose build, test suite and results ctest checks (aarch64, armhf)")
option(EXCAVATOR_CROSS_TEST_SUITE "Build and run the whole unit and scenario suite of each cross preset under qemu" ON)
option(EXCAVATOR_CROSS_TEST_STATIC "Build the aarch64-static preset and run it without a target C library (a full extra build: off in the default run)" OFF)
set(EXCAVATOR_CROSS_TEST_JOBS 2 CACHE STRING "Parallel jobs of the cross sub-builds")

# The cross suite runs as `ctest --preset <preset>` would, but in the sub-build: a test
# preset's directory is always its configure preset's binaryDir, so its filter, jobs and
# timeout are read from CMakePresets.json (test preset "cross-base") instead of repeated here.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/CMakePresets.json")
file(READ "${PROJECT_SOURCE_DIR}/CMakePresets.json" presets_json)
string(JSON test_preset_count LENGTH "${presets_json}" testPresets)
math(EXPR last_test_preset "${test_preset_count} - 1")
set(cross_suite_args "")
foreach(i RANGE ${last_test_preset})
  string(JSON name GET "${presets_json}" testPresets ${i} name)
  if(name STREQUAL "cross-base")
    string(JSON exclude_labels GET "${presets_json}" testPresets ${i} filter exclude label)
    string(JSON suite_jobs GET "${presets_json}" testPresets ${i} execution jobs)
    string(JSON suite_timeout GET "${presets_json}" testPresets ${i} execution timeout)
    set(cross_suite_args --label-exclude "${exclude_labels}" -j ${suite_jobs} --timeout ${suite_timeout}
                         --output-on-failure)
  endif()
endforeach()
if(NOT cross_suite_args)
  message(FATAL_ERROR "CMakePresets.json has no test preset 'cross-base' (filter, jobs, timeout of the cross suites)")
endif()

set(bus_programs excavator-sim excavator-controller excavator-plant)
string(JOIN " " bus_programs_words ${bus_programs})  # for the `sh -c` command lines below
cmake_path(SET VCAN_SANDBOX NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/vcan-sandbox")

foreach(preset IN LISTS EXCAVATOR_CROSS_TEST_PRESETS)
  if(preset STREQUAL "aarch64")
    set(triple aarch64-linux-gnu)
    set(qemu_name qemu-aarch64-static)
    set(expect bit-identical)
  elseif(preset STREQUAL "armhf")
    set(triple arm-linux-gnueabihf)
    set(qemu_name qemu-arm-static)
    set(expect tolerance)
  else()
    message(FATAL_ERROR "EXCAVATOR_CROSS_TEST_PRESETS: unknown preset '${preset}' (aarch64, armhf)")
  endif()

  find_program(EXCAVATOR_CROSS_CXX_${preset} ${triple}-g++)
  find_program(EXCAVATOR_CROSS_QEMU_${preset} ${qemu_name})
  if(NOT EXCAVATOR_CROSS_CXX_${preset} OR NOT EXCAVATOR_CROSS_QEMU_${preset})
    message(STATUS "cross tests for ${preset}: ${triple}-g++ or ${qemu_name} not found, not registered")
    continue()
  endif()

  set(sub_build "${CMAKE_BINARY_DIR}/cross-${preset}")
  # One sub-build for the programs and the suite: with the suite, everything is built
  # (programs, libraries, test binaries); without it, only the programs.
  if(EXCAVATOR_CROSS_TEST_SUITE)
    set(build_targets "")
  else()
    set(build_targets "--target ${bus_programs_words}")
  endif()
  # `-B` replaces the preset's binaryDir, so the test never touches build-${preset}/.
  add_test(NAME cross_${preset}_build
    COMMAND sh -c "\"$0\" --preset ${preset} -B \"$1\" -DEXCAVATOR_BUILD_TESTS=${EXCAVATOR_CROSS_TEST_SUITE} && \"$0\" --build \"$1\" -j ${EXCAVATOR_CROSS_TEST_JOBS} ${build_targets}"
            "${CMAKE_COMMAND}" "${sub_build}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  # RUN_SERIAL: the build takes both cores for minutes, which would make the real-time HIL
  # tests miss deadlines for reasons of their own.
  set_tests_properties(cross_${preset}_build PROPERTIES
    LABELS cross
    TIMEOUT 3600
    RUN_SERIAL TRUE
    FIXTURES_SETUP cross_${preset}_programs)

  add_test(NAME cross_${preset}_matches_host
    COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/cross_determinism.py"
            "$<TARGET_FILE_DIR:excavator-sim>" "${sub_build}/bin" "${EXCAVATOR_CROSS_QEMU_${preset}}"
            --expect ${expect})
  set_tests_properties(cross_${preset}_matches_host PROPERTIES
    LABELS cross
    TIMEOUT 600
    FIXTURES_REQUIRED cross_${preset}_programs)

  if(EXCAVATOR_CROSS_TEST_SUITE)
    # The suite under qemu-user, as `ctest --preset ${preset}` runs it (CMakePresets.json).
    # RUN_SERIAL: it takes both cores for minutes.
    add_test(NAME cross_${preset}_suite
      COMMAND "${CMAKE_CTEST_COMMAND}" --test-dir "${sub_build}" ${cross_suite_args})
    set_tests_properties(cross_${preset}_suite PROPERTIES
      LABELS cross
      TIMEOUT 3600
      RUN_SERIAL TRUE
      FIXTURES_REQUIRED cross_${preset}_programs)
  endif()

  # The ARM controller in the loop: its lockstep dig over vcan0 (tools/vcan-sandbox) under
  # qemu-user against the host's plant equals the host controller's bit for bit (bus.log per
  # CAN identifier, summary.json, trajectory.csv); and its footprint (docs/PERFORMANCE.md).
  # Labels cross and hil: they boot the sandbox, hence RUN_SERIAL like the HIL tests.
  # aarch64 only for the dig: armhf rounds differently (cross_determinism.py) and is not
  # expected to be bit-identical.
  if(preset STREQUAL "aarch64")
    add_test(NAME cross_${preset}_lockstep_dig_over_bus
      COMMAND "${VCAN_SANDBOX}" --timeout 900 --
              /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/cross_hil_dig.py"
              --host-bin "$<TARGET_FILE_DIR:excavator-controller>" --cross-bin "${sub_build}/bin" --arch ${preset}
              --work "${CMAKE_CURRENT_BINARY_DIR}/hil-${preset}")
    set_tests_properties(cross_${preset}_lockstep_dig_over_bus PROPERTIES
      LABELS "cross;hil" RUN_SERIAL TRUE TIMEOUT 1200
      FIXTURES_REQUIRED cross_${preset}_programs)
  endif()
  # Goals: at most 1 MiB of text; the stack limit is far above the measured ~34 kB, so that it
  # fails only on a real change (a large array on the stack), not on noise.
  add_test(NAME cross_${preset}_controller_footprint
    COMMAND "${VCAN_SANDBOX}" --timeout 900 --
            /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/footprint.py"
            --host-bin "$<TARGET_FILE_DIR:excavator-controller>" --cross "${preset}=${sub_build}/bin"
            --work "${CMAKE_CURRENT_BINARY_DIR}/footprint-${preset}" --max-text-bytes 1048576 --max-stack-bytes 262144)
  set_tests_properties(cross_${preset}_controller_footprint PROPERTIES
    LABELS "cross;hil" RUN_SERIAL TRUE TIMEOUT 1200
    FIXTURES_REQUIRED cross_${preset}_programs)
endforeach()

# The fully static aarch64 programs (preset aarch64-static) under qemu-aarch64-static without
# -L: no target loader, no target libc. cross_determinism.py --no-sysroot checks that the
# programs are static, that a dynamic one fails this way (so the check can fail), and that
# the static excavator-sim's dig equals the host's.
if(EXCAVATOR_CROSS_TEST_STATIC AND EXCAVATOR_CROSS_CXX_aarch64 AND EXCAVATOR_CROSS_QEMU_aarch64)
  set(static_build "${CMAKE_BINARY_DIR}/cross-aarch64-static")
  add_test(NAME cross_aarch64_static_build
    COMMAND sh -c "\"$0\" --preset aarch64-static -B \"$1\" && \"$0\" --build \"$1\" -j ${EXCAVATOR_CROSS_TEST_JOBS} --target ${bus_programs_words}"
            "${CMAKE_COMMAND}" "${static_build}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cross_aarch64_static_build PROPERTIES
    LABELS cross
    TIMEOUT 3600
    RUN_SERIAL TRUE
    FIXTURES_SETUP cross_aarch64_static_programs)

  set(dynamic_reference "")
  if("aarch64" IN_LIST EXCAVATOR_CROSS_TEST_PRESETS)
    set(dynamic_reference --dynamic-reference "${CMAKE_BINARY_DIR}/cross-aarch64/bin/excavator-sim")
  endif()
  add_test(NAME cross_aarch64_static_runs_without_libc
    COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/cross_determinism.py"
            "$<TARGET_FILE_DIR:excavator-sim>" "${static_build}/bin" "${EXCAVATOR_CROSS_QEMU_aarch64}"
            --no-sysroot --expect bit-identical ${dynamic_reference})
  set_tests_properties(cross_aarch64_static_runs_without_libc PROPERTIES
    LABELS cross
    TIMEOUT 600
    FIXTURES_REQUIRED "cross_aarch64_static_programs;cross_aarch64_programs")
endif()
