# tools/fw_config: the gimbal-fw config file (the scenario sections plus [firmware],
# [realtime] and [board]). Host/board Linux, toml++.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
get_target_property(_toml_includes PkgConfig::TOMLPLUSPLUS INTERFACE_INCLUDE_DIRECTORIES)
if(_toml_includes)
  set_target_properties(PkgConfig::TOMLPLUSPLUS PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_toml_includes}")
endif()
find_package(fmt REQUIRED)
add_library(gimbal_fw_config src/host_config.cpp)
target_include_directories(gimbal_fw_config PUBLIC include)
target_link_libraries(gimbal_fw_config
  PUBLIC gimbal_fw_app gimbal_scenario gimbal_linux_realtime gimbal_platform_gpiod
         gimbal_platform_pwm
  PRIVATE PkgConfig::TOMLPLUSPLUS fmt::fmt gimbal_warnings)
