# tools/fw_config: the gimbal-fw config file (the gimbal's sections plus [firmware],
# [realtime] and [board]), read with platform/config's TOML reader. Host/board Linux.
find_package(fmt REQUIRED)
add_library(gimbal_fw_config src/host_config.cpp src/firmware_check.cpp)
add_library(gimbal::fw_config ALIAS gimbal_fw_config)
target_include_directories(gimbal_fw_config PUBLIC include)
target_link_libraries(gimbal_fw_config
  PUBLIC gimbal::fw_app gimbal::config gimbal::linux_realtime gimbal::platform_gpiod
         gimbal::platform_pwm
  PRIVATE gimbal::platform_clock fmt::fmt gimbal::warnings)
