# Tests of excavator-bus-recorder's parts (tools/bus_recorder).
#
# Unit (label unit): the machine-time stamping of lockstep logs on hand-built arrivals.
excavator_add_gtest(test_lockstep_timeline
  SOURCES lockstep_timeline_test.cpp
  LIBS excavator_lockstep_timeline
  LABELS unit)

# Over vcan0 inside tools/vcan-sandbox (label hil): every kind of frame cansend can put on the
# bus (standard, extended, remote, CAN FD) is in the recorder's log, equal to candump -L's,
# and the recorder's count equals the interface's. Host only (the sandbox runs host programs).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING AND TARGET excavator-bus-recorder)
  cmake_path(SET VCAN_SANDBOX NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/vcan-sandbox")
  add_test(NAME bus_recorder_records_every_frame
    COMMAND "${VCAN_SANDBOX}" --timeout 120 --
            "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/recorder_records_every_frame.py"
            --bin "$<TARGET_FILE_DIR:excavator-bus-recorder>" --work "${CMAKE_CURRENT_BINARY_DIR}/every-frame")
  set_tests_properties(bus_recorder_records_every_frame PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 300)
endif()
