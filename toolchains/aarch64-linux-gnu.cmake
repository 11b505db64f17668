# 64-bit ARM Linux (e.g. an i.MX8 or Raspberry Pi 4 controller). Debian: g++-aarch64-linux-gnu.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(EXCAVATOR_CROSS_TRIPLE aarch64-linux-gnu)
set(EXCAVATOR_QEMU_ARCH aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross-common.cmake)
