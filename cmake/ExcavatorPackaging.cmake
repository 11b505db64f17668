# Debian packages of the install components (cmake/ExcavatorInstall.cmake), with CPack's DEB
# generator: `tools/package host|aarch64|armhf` configures, builds and runs cpack.
#
#   excavator-controller  the board's package: controller, conffiles, DBC, systemd unit, docs
#   excavator-tools       plant simulator, in-process simulation, recorder, trace, report, gains
#   excavator-dev         the controller core for find_package(Excavator)
#
# Depends comes from the binaries themselves (dpkg-shlibdeps): on the host from the symbols
# files of the installed amd64 libraries; for a cross build from the Debian cross libraries in
# /usr/<triple>/lib, whose shlibs files name the target's real packages (libc6:arm64 …) at the
# cross library's version (Debian 12: glibc 2.36, GCC 12), which is stricter than the symbol
# versions the binaries need (README: the glibc floor). A fully static build depends on nothing.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME excavator)
set(CPACK_PACKAGE_VENDOR "Excavator digging controller project")
set(CPACK_PACKAGE_CONTACT "Excavator digging controller project <excavator-controller@localhost>")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
# Each package's description below starts with its own synopsis line. CPack would put this
# summary in front of it unless it is CPack's own default text, which it leaves out.
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${CMAKE_PROJECT_NAME} built using CMake")
set(CPACK_PACKAGE_HOMEPAGE_URL "file:///usr/share/doc/excavator-controller/README.md")
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL controller tools dev)
# Install into a staging root (DESTDIR) with the real prefix, so the files outside it
# (/etc/excavator, /etc/default) land in the package and the unit names /usr/bin.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(CPACK_PACKAGING_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)

if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  elseif(CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE armhf)
  else()
    message(FATAL_ERROR "packaging: no Debian architecture known for CMAKE_SYSTEM_PROCESSOR '${CMAKE_SYSTEM_PROCESSOR}'")
  endif()
  # dpkg-shlibdeps resolves the target's libraries here, not in the build machine's /lib.
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "/usr/${EXCAVATOR_CROSS_TRIPLE}/lib")
endif()

set(CPACK_DEBIAN_CONTROLLER_PACKAGE_NAME excavator-controller)
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_SECTION misc)
# ip (iproute2) brings the CAN interface up in the unit's ExecStartPre.
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_DEPENDS "iproute2")
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_RECOMMENDS "systemd")
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_SUGGESTS "can-utils")
set(CPACK_COMPONENT_CONTROLLER_DESCRIPTION
    "Real-time digging controller for a hydraulic excavator
Computed-torque and PD position-force controller of the digging stroke
(Andrade-Cetto & Koivo) as a Linux process on a SocketCAN interface, with
its configuration (/etc/excavator/controller.toml), the bus's DBC file and
the systemd unit excavator-controller@<interface>.service.")
set(EXCAVATOR_DEB_SYSCONFDIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}")
configure_file("${PROJECT_SOURCE_DIR}/packaging/debian/conffiles.in" "${CMAKE_CURRENT_BINARY_DIR}/packaging/debian/conffiles" @ONLY)
set(CPACK_DEBIAN_CONTROLLER_PACKAGE_CONTROL_EXTRA
    "${CMAKE_CURRENT_BINARY_DIR}/packaging/debian/conffiles"
    "${PROJECT_SOURCE_DIR}/packaging/debian/postinst"
    "${PROJECT_SOURCE_DIR}/packaging/debian/prerm"
    "${PROJECT_SOURCE_DIR}/packaging/debian/postrm")

set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME excavator-tools)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION misc)
set(CPACK_COMPONENT_TOOLS_DESCRIPTION
    "Test bench for the excavator digging controller
excavator-plant (the simulated excavator and soil on a CAN bus),
excavator-sim (controller and plant in one process), excavator-bus-recorder,
excavator-trace, excavator-hil-report and excavator-gains.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME excavator-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4)")
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "Excavator digging controller core for CMake projects
find_package(Excavator) gives Excavator::firmware (model, control, app),
Excavator::protocol (the bus codec generated from the DBC) and
Excavator::hal_io (the ports), as static libraries with their headers.")

include(CPack)
