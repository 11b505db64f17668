# The README's ARM claim, tested: the cross presets build the programs, they start under
# qemu-user, and the ARM excavator-sim gives the host's results (cross_determinism.py says
# how exactly, and why). Registered only where the Debian cross compiler and qemu-user-static
# are installed (tools/install-deps --cross).
#
# Each preset is configured and built at test time into its own sub-build of this build tree
# (kept between runs, so later runs rebuild only what changed), from the source tree, with
# the preset's toolchain and cache variables. aarch64 is bit-identical to the host; armhf is
# compared within the stated tolerances. Add armhf with -DEXCAVATOR_CROSS_TEST_PRESETS="aarch64;armhf".
set(EXCAVATOR_CROSS_TEST_PRESETS "aarch64" CACHE STRING
    "Cross presets whose build and results ctest checks (aarch64, armhf)")
set(EXCAVATOR_CROSS_TEST_JOBS 2 CACHE STRING "Parallel jobs of the cross sub-builds")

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
  # `-B` replaces the preset's binaryDir, so the test never touches build-${preset}/.
  add_test(NAME cross_${preset}_build
    COMMAND sh -c "\"$0\" --preset ${preset} -B \"$1\" && \"$0\" --build \"$1\" -j ${EXCAVATOR_CROSS_TEST_JOBS} --target excavator-sim excavator-controller excavator-plant"
            "${CMAKE_COMMAND}" "${sub_build}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  # RUN_SERIAL: the build takes both cores for minutes, which would make the real-time HIL
  # tests miss deadlines for reasons of their own.
  set_tests_properties(cross_${preset}_build PROPERTIES
    LABELS cross
    TIMEOUT 1800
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
endforeach()
