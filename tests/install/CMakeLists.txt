# Install tests (label install): `cmake --install` of this build into a scratch prefix, then
# what lands there is used as a user would (tests/install/install_test.py says what each
# checks). Host builds only: they run the installed programs and a downstream build directly.
cmake_path(SET VCAN_SANDBOX NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../tools/vcan-sandbox")
set(install_test /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/install_test.py")

# find_package(Excavator) from a downstream project, against the installed tree.
add_test(NAME install_downstream_project
  COMMAND ${install_test} downstream --build-dir "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/downstream"
          --cmake "${CMAKE_COMMAND}" --cxx "${CMAKE_CXX_COMPILER}")
set_tests_properties(install_downstream_project PROPERTIES LABELS install TIMEOUT 900)

find_program(EXCAVATOR_SYSTEMD_ANALYZE systemd-analyze)
if(EXCAVATOR_SYSTEMD_ANALYZE)
  add_test(NAME install_systemd_unit_verifies
    COMMAND ${install_test} unit --build-dir "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/unit"
            --cmake "${CMAKE_COMMAND}")
  set_tests_properties(install_systemd_unit_verifies PROPERTIES LABELS install TIMEOUT 300)
else()
  message(STATUS "install_systemd_unit_verifies: systemd-analyze not found (Debian package systemd), not registered")
endif()

# The unit's privileges suffice, inside the vcan sandbox (label hil as well: it boots it).
add_test(NAME install_service_privileges
  COMMAND "${VCAN_SANDBOX}" --timeout 240 --
          ${install_test} privileges --build-dir "${CMAKE_BINARY_DIR}" --work "${CMAKE_CURRENT_BINARY_DIR}/privileges"
          --cmake "${CMAKE_COMMAND}")
set_tests_properties(install_service_privileges PROPERTIES LABELS "install;hil" RUN_SERIAL TRUE TIMEOUT 400)
