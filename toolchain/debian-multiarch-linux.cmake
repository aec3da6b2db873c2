# Shared part of the Linux board toolchains (aarch64-linux-gnu.cmake, arm-linux-gnueabihf.cmake):
# Debian 12's cross compiler for GIMBAL_CROSS_TRIPLET, the target's libraries from Debian's
# multiarch packages (libfmt-dev:arm64 ... in /usr/lib/<triplet>; tools/ensure-deps cross), the
# arch-independent headers (Eigen, CLI11, nlohmann-json, toml++'s, fmt's, gpiod.h) from the
# host's /usr/include, and the tests run by ctest under qemu user-mode emulation.
# In: GIMBAL_CROSS_TRIPLET (aarch64-linux-gnu), GIMBAL_CROSS_PROCESSOR (aarch64),
#     GIMBAL_CROSS_QEMU (qemu-aarch64).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${GIMBAL_CROSS_PROCESSOR})
# find_library / find_package look in <prefix>/lib/<triplet>: /usr/lib/aarch64-linux-gnu, never
# the host's /usr/lib/x86_64-linux-gnu.
set(CMAKE_LIBRARY_ARCHITECTURE ${GIMBAL_CROSS_TRIPLET})

# The project is C++ only; googletest's sources (tests/CMakeLists.txt) also enable C.
set(CMAKE_C_COMPILER ${GIMBAL_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${GIMBAL_CROSS_TRIPLET}-g++)

# FMA contraction off, as on the host: GCC's default -ffp-contract=fast fuses a*b+c into one
# fmadd/vfma on the board, which x86-64 (no -mfma) never does, so results would differ from the
# host's in the last bits (docs/toolchains.md).
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")

# Two roots: /usr/<triplet> (the cross compiler's libc and libstdc++) and / (multiarch: the
# target's libraries in /usr/lib/<triplet>, the CMake packages of the header-only libraries in
# /usr/share). Programs (pkg-config, python3) are the host's.
set(CMAKE_FIND_ROOT_PATH /usr/${GIMBAL_CROSS_TRIPLET} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (libgpiod, toml++) sees only the target's .pc files and the arch-independent ones;
# Debian 12 ships no <triplet>-pkg-config wrapper, so the host's with its search path replaced.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${GIMBAL_CROSS_TRIPLET}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# ctest (and gtest_discover_tests at build time) run the target's programs under qemu-user. -L /
# runs them on the target's own multiarch runtime: the dynamic loader /lib/ld-linux-<arch>.so.*
# and libc from libc6:arm64 (pulled in by the -dev packages), which match. Not -L
# /usr/<triplet>: that loader is the cross package's older glibc build (2.36-8cross1, while
# libc6:arm64 is 2.36-9+deb12u<n>), and qemu still finds libc.so.6 in /lib/<triplet>, so the
# loader and libc disagree on glibc's private state and the second pthread_create walks its
# stack cache for ever (docs/toolchains.md). A host script that runs a built program takes the
# emulator from the target's CROSSCOMPILING_EMULATOR property (tests/drivers/can/CMakeLists.txt).
set(CMAKE_CROSSCOMPILING_EMULATOR /usr/bin/${GIMBAL_CROSS_QEMU} -L /)
