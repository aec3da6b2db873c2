# The reference board, 32-bit: ARMv7-A hard-float Linux (Debian armhf: -march=armv7-a+fp
# -mfpu=vfpv3-d16 -mthumb are the compiler's defaults). Debian 12's g++-arm-linux-gnueabihf
# (GCC 12), the target's libraries from the :armhf multiarch packages, tests under
# qemu-arm -L /. Used by the armhf preset and tools/run-cross-tests;
# what it sets is in debian-multiarch-linux.cmake and docs/toolchains.md.
set(GIMBAL_CROSS_TRIPLET arm-linux-gnueabihf)
set(GIMBAL_CROSS_PROCESSOR arm)
set(GIMBAL_CROSS_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch-linux.cmake)
# GCC 12's -Wrestrict false positive in libstdc++'s std::string concatenation (GCC PR 105329,
# fixed in GCC 13), which on 32-bit targets fires wherever operator+ on strings is inlined
# (first seen in platform/sim/scenario/src/config_load.cpp). Only that warning; -Werror stays for the
# rest (the Cortex-M7 build turns it off for one file, tests/CMakeLists.txt for gtest).
string(APPEND CMAKE_CXX_FLAGS_INIT " -Wno-restrict")
