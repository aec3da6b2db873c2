# Hardware quadrature counters through the Linux counter subsystem's sysfs (no extra package).
add_library(gimbal_platform_counter src/sysfs_counter.cpp)
add_library(gimbal::platform_counter ALIAS gimbal_platform_counter)
target_include_directories(gimbal_platform_counter PUBLIC include)
target_link_libraries(gimbal_platform_counter PUBLIC gimbal::hal PRIVATE gimbal::core_flags)
