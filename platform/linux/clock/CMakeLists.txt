# hal::MonotonicClock on CLOCK_MONOTONIC (docs/platform/linux.md) and hal::TickWaiter on
# clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) (docs/firmware/scheduler.md); hal::WallClock on
# CLOCK_REALTIME (the warm start's elapsed time).
add_library(gimbal_platform_clock src/monotonic_clock.cpp src/tick_waiter.cpp src/wall_clock.cpp)
add_library(gimbal::platform_clock ALIAS gimbal_platform_clock)
target_include_directories(gimbal_platform_clock PUBLIC include)
target_link_libraries(gimbal_platform_clock PUBLIC gimbal::hal gimbal::estimator PRIVATE gimbal::warnings)
