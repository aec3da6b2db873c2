# tools/fw_config: the gimbal-fw config file (the scenario sections plus [firmware],
# [realtime] and [board]). Host/board Linux, toml++.
include(${PROJECT_SOURCE_DIR}/cmake/tomlplusplus.cmake)
find_package(fmt REQUIRED)
add_library(gimbal_fw_config src/host_config.cpp src/firmware_check.cpp)
target_include_directories(gimbal_fw_config PUBLIC include)
target_link_libraries(gimbal_fw_config
  PUBLIC gimbal_fw_app gimbal_scenario gimbal_linux_realtime gimbal_platform_gpiod
         gimbal_platform_pwm
  PRIVATE gimbal_platform_clock PkgConfig::TOMLPLUSPLUS fmt::fmt gimbal_warnings)
