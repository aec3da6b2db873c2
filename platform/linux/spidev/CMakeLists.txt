# hal::SpiDevice over /dev/spidevB.C (docs/platform/linux.md).
add_library(gimbal_platform_spidev src/spidev_device.cpp)
target_include_directories(gimbal_platform_spidev PUBLIC include)
target_link_libraries(gimbal_platform_spidev PUBLIC gimbal_hal PRIVATE gimbal_warnings)
