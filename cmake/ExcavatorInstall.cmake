# What `cmake --install` puts where, the CMake package for downstream projects, and the
# Debian packages (cmake/ExcavatorPackaging.cmake; tools/package builds them). Included by the
# top-level CMakeLists.txt after every target exists.
#
# Three install components, one Debian package each:
#   controller  excavator-controller, its configuration (/etc/excavator/controller.toml), the
#               DBC, the systemd unit excavator-controller@.service, the documentation
#   tools       excavator-plant, -sim, -bus-recorder, -trace, -hil-report, -gains
#   dev         the controller core as a CMake package: find_package(Excavator) gives
#               Excavator::firmware, Excavator::protocol, Excavator::hal_io
# The controller is what a board needs; the tools are what a test bench or a developer's
# machine needs, and nothing on a board should pull in a plant simulator.
#
# Layout, for the /usr prefix of the packages (any other prefix: the same below it, with the
# configuration in <prefix>/etc):
#   /usr/bin/excavator-*                      /usr/share/excavator/excavator.dbc
#   /etc/excavator/controller.toml            /etc/default/excavator-controller
#   /usr/lib/systemd/system/excavator-controller@.service
#   /usr/share/doc/excavator-controller/      README.md, docs/*.md, examples/
#   /usr/include/excavator/{firmware,hal}/…   /usr/lib/<multiarch>/libexcavator_*.a
#   /usr/lib/<multiarch>/cmake/Excavator/
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(EXCAVATOR_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/excavator")
set(EXCAVATOR_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/excavator")
set(EXCAVATOR_INSTALL_DOCDIR "${CMAKE_INSTALL_DATADIR}/doc/excavator-controller")
set(EXCAVATOR_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/Excavator")
# Where Debian's systemd looks for units installed by packages (/usr/lib, merged with /lib).
set(EXCAVATOR_INSTALL_UNITDIR "lib/systemd/system")
# GNUInstallDirs puts the configuration of the /usr prefix in /etc (absolute), that of any
# other prefix in <prefix>/etc; the relative form follows `cmake --install --prefix`.
if(CMAKE_INSTALL_FULL_SYSCONFDIR STREQUAL "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}")
  set(EXCAVATOR_INSTALL_SYSCONFDIR "${CMAKE_INSTALL_SYSCONFDIR}")
else()
  set(EXCAVATOR_INSTALL_SYSCONFDIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}")
endif()

# --- programs ----------------------------------------------------------------------------
install(TARGETS excavator-controller RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT controller)
foreach(program IN ITEMS excavator-plant excavator-sim excavator-bus-recorder excavator-trace
                         excavator-hil-report excavator-gains)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT tools)
  else()
    message(STATUS "install: ${program} is not a target of this tree, not installed")
  endif()
endforeach()

# --- the controller's files ----------------------------------------------------------------
# The full default configuration, every key with its unit and source: the operator edits
# values in place (the program overlays it on the same built-in defaults, so an unedited file
# changes nothing). A conffile in the package (packaging/debian/conffiles.in).
install(FILES "${PROJECT_SOURCE_DIR}/config/default.toml"
        DESTINATION "${EXCAVATOR_INSTALL_SYSCONFDIR}/excavator" RENAME controller.toml COMPONENT controller)
install(FILES "${PROJECT_SOURCE_DIR}/packaging/default/excavator-controller"
        DESTINATION "${EXCAVATOR_INSTALL_SYSCONFDIR}/default" COMPONENT controller)
install(FILES "${EXCAVATOR_DBC}" DESTINATION "${EXCAVATOR_INSTALL_DATADIR}" COMPONENT controller)
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION "${EXCAVATOR_INSTALL_DOCDIR}" COMPONENT controller)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${EXCAVATOR_INSTALL_DOCDIR}/docs"
        COMPONENT controller FILES_MATCHING PATTERN "*.md")
install(FILES "${PROJECT_SOURCE_DIR}/packaging/examples/80-excavator-can0.network"
        DESTINATION "${EXCAVATOR_INSTALL_DOCDIR}/examples" COMPONENT controller)

# The unit names the program and the configuration by absolute path, so it is written when
# installing, for the prefix that install really uses (`cmake --install --prefix P`, or /usr
# inside a package's staging directory).
install(CODE "set(EXCAVATOR_UNIT_TEMPLATE \"${PROJECT_SOURCE_DIR}/packaging/systemd/excavator-controller@.service.in\")
set(EXCAVATOR_INSTALL_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
set(EXCAVATOR_INSTALL_SYSCONFDIR \"${EXCAVATOR_INSTALL_SYSCONFDIR}\")
set(EXCAVATOR_INSTALL_DOCDIR \"${EXCAVATOR_INSTALL_DOCDIR}\")
set(EXCAVATOR_INSTALL_UNITDIR \"${EXCAVATOR_INSTALL_UNITDIR}\")" COMPONENT controller)
install(SCRIPT "${PROJECT_SOURCE_DIR}/packaging/cmake/install_systemd_unit.cmake" COMPONENT controller)

# --- the controller core as a CMake package ------------------------------------------------
# Static libraries: the firmware is small, and a downstream controller binary should not
# depend on a shared library's version at run time.
set_target_properties(excavator_firmware PROPERTIES EXPORT_NAME firmware)
set_target_properties(excavator_protocol PROPERTIES EXPORT_NAME protocol)
set_target_properties(excavator_hal_io PROPERTIES EXPORT_NAME hal_io)
# The project's warning options reach the libraries as a PRIVATE link of excavator_options;
# CMake exports a static library's private links (as $<LINK_ONLY:…>), so the interface target
# must be exported too. Downstream it adds nothing: LINK_ONLY carries no compile options.
set_target_properties(excavator_options PROPERTIES EXPORT_NAME build_options)
install(TARGETS excavator_firmware excavator_protocol excavator_hal_io excavator_options
        EXPORT ExcavatorTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT dev
        INCLUDES DESTINATION "${EXCAVATOR_INSTALL_INCLUDEDIR}")
install(EXPORT ExcavatorTargets NAMESPACE Excavator:: DESTINATION "${EXCAVATOR_INSTALL_CMAKEDIR}" COMPONENT dev)

# Every header of the exported libraries, under the paths the sources include them by.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/firmware/model" "${PROJECT_SOURCE_DIR}/firmware/control"
                  "${PROJECT_SOURCE_DIR}/firmware/app"
        DESTINATION "${EXCAVATOR_INSTALL_INCLUDEDIR}/firmware" COMPONENT dev FILES_MATCHING PATTERN "*.hpp")
# Only the configuration's data types: the TOML loader (config_file.hpp) is not exported.
install(FILES "${PROJECT_SOURCE_DIR}/firmware/config/dig_configuration.hpp"
        DESTINATION "${EXCAVATOR_INSTALL_INCLUDEDIR}/firmware/config" COMPONENT dev)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/hal/io" "${PROJECT_SOURCE_DIR}/hal/protocol"
        DESTINATION "${EXCAVATOR_INSTALL_INCLUDEDIR}/hal" COMPONENT dev FILES_MATCHING PATTERN "*.hpp")
install(FILES "$<TARGET_PROPERTY:excavator_protocol,BINARY_DIR>/generated/hal/protocol/excavator_messages.hpp"
        DESTINATION "${EXCAVATOR_INSTALL_INCLUDEDIR}/hal/protocol" COMPONENT dev)

configure_package_config_file("${PROJECT_SOURCE_DIR}/packaging/cmake/ExcavatorConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/ExcavatorConfig.cmake"
  INSTALL_DESTINATION "${EXCAVATOR_INSTALL_CMAKEDIR}"
  PATH_VARS EXCAVATOR_INSTALL_INCLUDEDIR)
# 0.x: a minor version may change the interface.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ExcavatorConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ExcavatorConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/ExcavatorConfigVersion.cmake"
        DESTINATION "${EXCAVATOR_INSTALL_CMAKEDIR}" COMPONENT dev)

include("${CMAKE_CURRENT_LIST_DIR}/ExcavatorPackaging.cmake")
