# Install-time step of cmake/ExcavatorInstall.cmake: writes excavator-controller@.service from
# its template with the absolute paths of this install. Runs inside `cmake --install` (and
# CPack's staging install), where CMAKE_INSTALL_PREFIX is the prefix really used and DESTDIR,
# if set, the staging root. EXCAVATOR_INSTALL_* come from the install(CODE) before this.
set(EXCAVATOR_UNIT_BINDIR "${CMAKE_INSTALL_PREFIX}/${EXCAVATOR_INSTALL_BINDIR}")
set(EXCAVATOR_UNIT_DOCDIR "${CMAKE_INSTALL_PREFIX}/${EXCAVATOR_INSTALL_DOCDIR}")
if(IS_ABSOLUTE "${EXCAVATOR_INSTALL_SYSCONFDIR}")
  set(EXCAVATOR_UNIT_SYSCONFDIR "${EXCAVATOR_INSTALL_SYSCONFDIR}")
else()
  set(EXCAVATOR_UNIT_SYSCONFDIR "${CMAKE_INSTALL_PREFIX}/${EXCAVATOR_INSTALL_SYSCONFDIR}")
endif()
set(unit "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/${EXCAVATOR_INSTALL_UNITDIR}/excavator-controller@.service")
message(STATUS "Installing: ${unit}")
configure_file("${EXCAVATOR_UNIT_TEMPLATE}" "${unit}" @ONLY)
list(APPEND CMAKE_INSTALL_MANIFEST_FILES "${unit}")
