# platform/linux/systemd: the sd_notify(3) protocol written by hand (READY=1, WATCHDOG=1,
# STATUS=, STOPPING=1 as datagrams to $NOTIFY_SOCKET), so that gimbal-fw needs no libsystemd
# and the cross build needs no arm64 libsystemd (docs/board.md, "The service").
add_library(gimbal_platform_systemd src/sd_notify.cpp src/service_notifier.cpp)
add_library(gimbal::platform_systemd ALIAS gimbal_platform_systemd)
target_include_directories(gimbal_platform_systemd PUBLIC include)
target_link_libraries(gimbal_platform_systemd PUBLIC gimbal::hal PRIVATE gimbal::warnings)
