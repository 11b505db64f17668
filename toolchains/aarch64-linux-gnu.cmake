# 64-bit ARM Linux (e.g. an i.MX8 or Raspberry Pi 4 controller). Debian: g++-aarch64-linux-gnu.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(EXCAVATOR_CROSS_TRIPLE aarch64-linux-gnu)
set(EXCAVATOR_QEMU_ARCH aarch64)

# -ffp-contract=off (cmake/ExcavatorWarnings.cmake) stops the compiler from fusing a*b+c, but
# Eigen's NEON code fuses by itself: with __ARM_FEATURE_FMA defined (always, on AArch64) its
# Packet2d pmadd is vfmaq_f64, so every vectorised product rounds once where x86-64's SSE2
# rounds twice, and the digging runs drift apart from the host's within a second. Without the
# macro Eigen takes its vmlaq_f64 branch, which ACLE defines as an unfused multiply and add.
# Only Eigen reads this macro (not libstdc++, not glibc's headers); its large-matrix GEMM
# kernels still fuse, but fixed-size types, all the firmware uses, never reach them.
# Measured: excavator-sim's trajectory.csv and summary.json then equal the host's bit for bit
# (tests/cross/cross_determinism.py).
set(CMAKE_CXX_FLAGS_INIT "-U__ARM_FEATURE_FMA")

include(${CMAKE_CURRENT_LIST_DIR}/linux-cross-common.cmake)
