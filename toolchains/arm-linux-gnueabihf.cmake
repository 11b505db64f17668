# 32-bit ARM Linux, hard-float (Cortex-A7/A9 class). Debian: g++-arm-linux-gnueabihf.
set(CMAKE_SYSTEM_PROCESSOR arm)
set(EXCAVATOR_CROSS_TRIPLE arm-linux-gnueabihf)
set(EXCAVATOR_QEMU_ARCH arm)

# GCC notes on armhf that passing some aggregates (std::span of records) "changed in GCC 7.1":
# a warning about linking against objects built by GCC 6 or older, which never happens here
# (everything, libstdc++ included, comes from one compiler).
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")

# No NEON double-precision vectors on 32-bit ARM: Eigen computes double scalar by scalar here,
# and Debian's armhf glibc is built without FMA. Results differ from the x86-64 host's in the
# last bit of some products and of sin/cos/atan2/acos/pow, which the closed loop then amplifies
# (tests/cross/cross_determinism.py states the tolerances and why).
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross-common.cmake)
