# 32-bit ARM Linux, hard-float (Cortex-A7/A9 class). Debian: g++-arm-linux-gnueabihf.
set(CMAKE_SYSTEM_PROCESSOR arm)
set(EXCAVATOR_CROSS_TRIPLE arm-linux-gnueabihf)
set(EXCAVATOR_QEMU_ARCH arm)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross-common.cmake)
