# gimbal-fw: the firmware as a Linux process (--platform sim | linux). Needs libgpiod for the
# board's encoders; skipped with the GPIO adapter when libgpiod-dev is missing.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GPIOD QUIET libgpiod<2)
endif()
if(NOT GPIOD_FOUND)
  message(STATUS "gimbal-fw skipped: libgpiod 1.x not found (apt-get install libgpiod-dev)")
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
add_executable(gimbal-fw main.cpp)
target_link_libraries(gimbal-fw PRIVATE
  gimbal_fw_app gimbal_fw_config gimbal_lockstep gimbal_closed_loop gimbal_capture_recorder
  gimbal_platform_clock gimbal_platform_socketcan gimbal_platform_spidev gimbal_platform_gpiod
  gimbal_platform_pwm gimbal_linux_realtime gimbal_platform_cli
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt gimbal_warnings)
# [board] devices opened together (every missing one named), systemd notify + watchdog.
target_sources(gimbal-fw PRIVATE board_devices.cpp service.cpp)
target_link_libraries(gimbal-fw PRIVATE gimbal_platform_systemd)
# Installed and packaged by cmake/packaging.cmake.
