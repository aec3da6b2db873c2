# hal::CanBus over SocketCAN CAN_RAW (docs/platform/linux.md).
add_library(gimbal_platform_socketcan src/socketcan_bus.cpp)
add_library(gimbal::platform_socketcan ALIAS gimbal_platform_socketcan)
target_include_directories(gimbal_platform_socketcan PUBLIC include)
target_link_libraries(gimbal_platform_socketcan PUBLIC gimbal::hal PRIVATE gimbal::platform_clock gimbal::warnings)
