# platform/linux/realtime: SCHED_FIFO, mlockall, stack prefault and CPU affinity from the
# config, with warnings (not failures) where the process lacks the rights
# (docs/firmware/scheduler.md). Linux start-up code: allocates, never in the loop.
find_package(fmt REQUIRED)
add_library(gimbal_linux_realtime src/realtime.cpp)
add_library(gimbal::linux_realtime ALIAS gimbal_linux_realtime)
target_include_directories(gimbal_linux_realtime PUBLIC include)
target_link_libraries(gimbal_linux_realtime PRIVATE fmt::fmt gimbal::warnings)
