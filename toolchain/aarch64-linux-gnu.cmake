# The reference board, 64-bit: aarch64 Linux (Debian arm64). Debian 12's g++-aarch64-linux-gnu
# (GCC 12), the target's libraries from the :arm64 multiarch packages, tests under
# qemu-aarch64 -L /. Used by the aarch64 preset and tools/run-cross-tests;
# what it sets is in debian-multiarch-linux.cmake and docs/toolchains.md.
set(GIMBAL_CROSS_TRIPLET aarch64-linux-gnu)
set(GIMBAL_CROSS_PROCESSOR aarch64)
set(GIMBAL_CROSS_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch-linux.cmake)
