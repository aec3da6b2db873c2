# hal::CanBus over SocketCAN CAN_RAW (docs/platform/linux.md).
add_library(gimbal_platform_socketcan src/socketcan_bus.cpp)
target_include_directories(gimbal_platform_socketcan PUBLIC include)
target_link_libraries(gimbal_platform_socketcan PUBLIC gimbal_hal PRIVATE gimbal_platform_clock gimbal_warnings)
