# hal::MonotonicClock on CLOCK_MONOTONIC (docs/platform/linux.md).
add_library(gimbal_platform_clock src/monotonic_clock.cpp)
target_include_directories(gimbal_platform_clock PUBLIC include)
target_link_libraries(gimbal_platform_clock PUBLIC gimbal_hal PRIVATE gimbal_warnings)
