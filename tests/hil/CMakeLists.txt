# HIL tests: the controller and the plant as two processes on a real SocketCAN bus, through
# tools/vcan-sandbox (user-mode Linux where the kernel has no CAN, as on CI). Run one at a
# time (RUN_SERIAL): the real-time cases measure deadlines on a shared CPU.
cmake_path(SET VCAN_SANDBOX NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/vcan-sandbox")
set(hil_cases lockstep-homogeneous lockstep-bilayered realtime-homogeneous realtime-bilayered
              kill-plant kill-controller bad-frames stop-controller)
foreach(case IN LISTS hil_cases)
  add_test(NAME hil_${case}
    COMMAND "${VCAN_SANDBOX}" --timeout 400 --
            /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/hil_cases.py"
            --bin "$<TARGET_FILE_DIR:excavator-controller>" --work "${CMAKE_CURRENT_BINARY_DIR}/runs" ${case})
  set_tests_properties(hil_${case} PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 600)
endforeach()

# The fault campaign's deterministic part (tools/fault-campaign --only ci: lockstep digs with a
# frozen encoder, an out-of-range reading that passes every end-to-end check, SIGINT to the
# controller, SIGTERM to the plant), one sandbox boot. The whole campaign, real-time faults
# included, is `tools/fault-campaign` (docs/RELIABILITY.md).
add_test(NAME hil_fault_campaign
  COMMAND "${VCAN_SANDBOX}" --timeout 400 --
          /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/hil/fault_campaign.py"
          --bin "$<TARGET_FILE_DIR:excavator-controller>" --out "${CMAKE_CURRENT_BINARY_DIR}/fault-campaign" --only ci)
set_tests_properties(hil_fault_campaign PROPERTIES LABELS hil RUN_SERIAL TRUE TIMEOUT 600)
