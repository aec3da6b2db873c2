# hal::SpiDevice over /dev/spidevB.C (docs/platform/linux.md).
add_library(gimbal_platform_spidev src/spidev_device.cpp)
add_library(gimbal::platform_spidev ALIAS gimbal_platform_spidev)
target_include_directories(gimbal_platform_spidev PUBLIC include)
target_link_libraries(gimbal_platform_spidev PUBLIC gimbal::hal PRIVATE gimbal::warnings)
