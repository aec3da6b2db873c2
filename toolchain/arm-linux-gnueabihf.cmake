# The reference board, 32-bit: ARMv7-A hard-float Linux (Debian armhf: -march=armv7-a+fp
# -mfpu=vfpv3-d16 -mthumb are the compiler's defaults). Debian 12's g++-arm-linux-gnueabihf
# (GCC 12), the target's libraries from the :armhf multiarch packages, tests under
# qemu-arm -L /. Used by the armhf preset and tools/run-cross-tests;
# what it sets is in debian-multiarch-linux.cmake and docs/toolchains.md.
set(GIMBAL_CROSS_TRIPLET arm-linux-gnueabihf)
set(GIMBAL_CROSS_PROCESSOR arm)
set(GIMBAL_CROSS_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch-linux.cmake)
