# Interop tests (docs/TRACES.md, "Interop"): the golden traces of tests/traces through
# third-party CAN tools and back into the controller's replay, so that a trace recorded or
# rewritten by can-utils or python-can means to the firmware what it meant on the bus.
# Host only (tests/CMakeLists.txt): they start excavator-trace and can-utils from Python.
if(NOT TARGET excavator-trace)
  return()
endif()

# python-can (python3-can) and can-utils' log2asc/asc2log on files: no CAN interface, about
# two seconds. Label trace, with the golden-trace replays.
add_test(NAME interop_trace_third_party
  COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/test_trace_interop.py")
set_tests_properties(interop_trace_third_party PROPERTIES
  ENVIRONMENT "EXCAVATOR_TRACE=$<TARGET_FILE:excavator-trace>"
  LABELS "trace;interop"
  TIMEOUT 120)

# On vcan0 inside tools/vcan-sandbox, one boot (label hil): canplayer plays a golden trace,
# candump -l records it and the recording replays into the controller; excavator-trace monitor
# watches the same playback (frames, E2E counts, hand-decoded values, rates near the DBC's).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  cmake_path(SET VCAN_SANDBOX NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/vcan-sandbox")
  cmake_path(SET golden_trace NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../traces/lockstep-homogeneous.log.xz")
  add_test(NAME interop_bus_tools_in_sandbox
    COMMAND "${VCAN_SANDBOX}" --timeout 120 --
            "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/bus_tools_in_sandbox.py"
            --trace-tool "$<TARGET_FILE:excavator-trace>" --golden "${golden_trace}"
            --work "${CMAKE_CURRENT_BINARY_DIR}/bus-tools")
  set_tests_properties(interop_bus_tools_in_sandbox PROPERTIES LABELS "hil;interop" RUN_SERIAL TRUE TIMEOUT 180)
endif()
