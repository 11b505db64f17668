# Tests of tools/vcan-sandbox, which gives the HIL tests a SocketCAN bus
# (vcan0) on any Linux host: directly when the host kernel has CAN, through
# user-mode Linux when it has not (as on CI). Labelled hil, like the tests
# that depend on it, so `ctest -LE hil` leaves them all out.

# Found from this directory rather than from CMAKE_SOURCE_DIR, so that the
# tests also work when this project is built as part of a bigger one.
cmake_path(SET VCAN_SANDBOX NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/vcan-sandbox")

# CAN frames sent inside the sandbox come back through candump.
add_test(NAME vcan_sandbox_roundtrip
  COMMAND "${VCAN_SANDBOX}" --timeout 60 -- "${CMAKE_CURRENT_SOURCE_DIR}/roundtrip.sh")

# Exit status, stdout, stderr, arguments, environment and working directory
# pass through the sandbox unchanged.
add_test(NAME vcan_sandbox_exit_code
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/exit_code.sh" "${VCAN_SANDBOX}")

# A sandbox boots in about two seconds; the TIMEOUT leaves room for a first
# run that has to apt-get install user-mode-linux and can-utils.
set_tests_properties(vcan_sandbox_roundtrip vcan_sandbox_exit_code PROPERTIES
  LABELS hil
  TIMEOUT 300)
