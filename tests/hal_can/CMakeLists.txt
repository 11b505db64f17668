# Tests of hal/can.
#
# Unit tests (label unit) run anywhere: the virtual and scripted buses, the fault-injecting
# decorator, error accounting and the candump log format.
excavator_add_gtest(test_hal_can
  SOURCES
    test_bus_health.cpp
    test_can_frame.cpp
    test_candump_log.cpp
    test_fault_injecting_bus.cpp
    test_frame_ring.cpp
    test_id_filter.cpp
    test_scripted_bus.cpp
    test_virtual_bus.cpp
  LIBS excavator_can excavator_allocation_counter
  LABELS unit)

# The candump log format against third-party tools (label unit: no CAN interface needed):
# python-can's CanutilsLogWriter/Reader (python3-can) and can-utils' log2long, log2asc and
# asc2log, through excavator-trace, the program built on hal/can/candump_log. Host only.
if(TARGET excavator-trace AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME hal_can_candump_third_party
    COMMAND "${EXCAVATOR_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/test_candump_third_party.py")
  set_tests_properties(hal_can_candump_third_party PROPERTIES
    ENVIRONMENT "EXCAVATOR_TRACE=$<TARGET_FILE:excavator-trace>"
    LABELS unit
    TIMEOUT 120)
endif()

# The receive path of SocketCanBus's wait (the batch's blocking recvmmsg, SO_RCVTIMEO set only
# when it changes) on a datagram socket pair: no CAN interface needed (label unit). Linux only;
# not when cross-compiling (under qemu-user the signal test would test qemu's emulation).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING)
  excavator_add_gtest(test_hal_can_receive SOURCES test_receive_batch.cpp LIBS excavator_can LABELS unit)
endif()

# SocketCanBus over a real vcan0 (label hil): one ctest entry runs the whole binary inside
# tools/vcan-sandbox (a user-mode Linux kernel with CAN where the host has none), so the test
# binary cannot be discovered test by test on the host. Linux only; not when cross-compiling
# (the sandbox runs host binaries).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING)
  cmake_path(SET VCAN_SANDBOX NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/vcan-sandbox")
  add_executable(test_hal_can_socketcan test_socket_can_bus.cpp)
  excavator_target_defaults(test_hal_can_socketcan)
  target_link_libraries(test_hal_can_socketcan PRIVATE
    excavator_can excavator_allocation_counter GTest::gtest GTest::gtest_main)
  add_test(NAME hal_can_socketcan
    COMMAND "${VCAN_SANDBOX}" --timeout 120 -- $<TARGET_FILE:test_hal_can_socketcan>)
  # The TIMEOUT leaves room for a first run that has to install user-mode-linux and can-utils.
  set_tests_properties(hal_can_socketcan PROPERTIES LABELS hil TIMEOUT 300)
endif()
