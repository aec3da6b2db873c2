# Cortex-M7 with the double-precision FPU (fpv5-d16), bare metal: arm-none-eabi-gcc 12 from
# Debian 12 (gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib).
# CMAKE_SYSTEM_NAME Generic makes the top-level CMakeLists.txt build only the portable core
# (estimator/, control/, hal/, drivers/, firmware/) and platform/mcu (startup, linker script,
# semihosting, the self-test image). Used by the cortex-m7 preset and tools/run-mcu-selftest;
# the image runs on qemu-system-arm -M mps2-an500 (docs/mcu.md).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size")
# No OS to link a test program against: the compiler checks build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# The same multilib (thumb/v7e-m+dp/hard) for every object and the link.
set(GIMBAL_MCU_ARCH_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
# -fno-exceptions -fno-rtti everywhere (the core adds them anyway, gimbal_core_flags);
# no thread-safe statics (one thread) and no atexit registration (the image never returns).
# -fstack-usage -fcallgraph-info=su: a .su and a .ci file beside each object, for the static
# worst-case stack depth of each firmware task (tools/mcu-stack-usage, docs/mcu.md).
set(CMAKE_CXX_FLAGS_INIT
    "${GIMBAL_MCU_ARCH_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -fstack-usage -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${GIMBAL_MCU_ARCH_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_ASM_FLAGS_INIT "${GIMBAL_MCU_ARCH_FLAGS}")
# platform/mcu provides the startup code and the linker script (no crt0, no rdimon).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${GIMBAL_MCU_ARCH_FLAGS} -nostartfiles -Wl,--gc-sections")

# Programs (the compiler, cmake's helpers) from the host; Eigen (header-only) from the host's
# /usr/include/eigen3 through its CMake package; no host libraries or headers otherwise.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
