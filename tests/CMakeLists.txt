include(${PROJECT_SOURCE_DIR}/cmake/ExcavatorGoogleTest.cmake)
include(GoogleTest)

add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(scenarios)
add_subdirectory(hal_protocol)
add_subdirectory(hal_can)
add_subdirectory(program)
add_subdirectory(support)
add_subdirectory(app)
add_subdirectory(hal_link)
add_subdirectory(plant)
add_subdirectory(teach)
if(TARGET excavator_lockstep_timeline)
  add_subdirectory(bus_recorder)
endif()
# Host only. A cross build (CMakePresets.json: aarch64, armhf) runs the suites above under
# qemu-user through CMAKE_CROSSCOMPILING_EMULATOR; these cannot run that way: the tool tests
# start the built programs from Python (no emulator in between), the sandbox and HIL tests boot
# user-mode Linux, a host program, around them, the golden-trace tests start excavator-trace
# from Python too, the cross tests cross-build this tree from the host, the install tests build
# a downstream project with the host's compiler, the fuzz and sanitize tests build sub-builds
# with the host's compilers, and the benchmarks need the target's Google Benchmark and would
# time the emulator.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tools)
  add_subdirectory(sandbox)
  add_subdirectory(hil)
  add_subdirectory(traces)
  add_subdirectory(interop)
  add_subdirectory(cross)
  add_subdirectory(install)
  add_subdirectory(architecture)
  add_subdirectory(fuzz)
  add_subdirectory(sanitize)
  if(EXCAVATOR_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
  endif()
endif()
