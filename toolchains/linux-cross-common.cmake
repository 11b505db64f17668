# Shared by the ARM Linux toolchain files: set EXCAVATOR_CROSS_TRIPLE before including.
#
# Libraries are searched only in the target's multiarch directories, while the header-only
# dependencies (Eigen, toml++) and their CMake/pkg-config files are architecture-independent
# and come from the build machine's /usr. Programs (python3 for code generation) run on the host.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${EXCAVATOR_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${EXCAVATOR_CROSS_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${EXCAVATOR_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH /usr/${EXCAVATOR_CROSS_TRIPLE} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# pkg-config must describe the target, not the build machine: without this it returns the
# host's .pc files (e.g. toml++'s, which links /usr/lib/x86_64-linux-gnu/libtomlplusplus.so
# and fails with "file in wrong format"). PKG_CONFIG_LIBDIR replaces the default search path:
# the target's multiarch directories, the architecture-independent /usr/share/pkgconfig, and
# last toolchains/pkgconfig with the header-only toml++ (see the comment in that file).
# Set on every read of this file, so re-configures triggered by the build see it too. A
# PKG_CONFIG_PATH of your own (a target sysroot's .pc files) is still searched first.
set(ENV{PKG_CONFIG_LIBDIR}
    "/usr/lib/${EXCAVATOR_CROSS_TRIPLE}/pkgconfig:/usr/${EXCAVATOR_CROSS_TRIPLE}/lib/pkgconfig:/usr/share/pkgconfig:${CMAKE_CURRENT_LIST_DIR}/pkgconfig")

# Run target programs (tests, generators) through qemu-user when the build needs to.
find_program(EXCAVATOR_QEMU qemu-${EXCAVATOR_QEMU_ARCH}-static)
if(EXCAVATOR_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${EXCAVATOR_QEMU} -L /usr/${EXCAVATOR_CROSS_TRIPLE})
endif()
