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
  gimbal::fw_app gimbal::fw_config gimbal::lockstep gimbal::closed_loop gimbal::capture_recorder
  gimbal::platform_clock gimbal::platform_socketcan gimbal::platform_spidev gimbal::platform_gpiod
  gimbal::platform_pwm gimbal::linux_realtime gimbal::platform_cli
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt gimbal::warnings)
# [board] devices opened together (every missing one named), systemd notify + watchdog.
target_sources(gimbal-fw PRIVATE board_devices.cpp service.cpp)
target_link_libraries(gimbal-fw PRIVATE gimbal::platform_systemd)
# Installed and packaged by cmake/packaging.cmake.
