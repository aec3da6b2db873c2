# gimbal-fw: the firmware on the board (--platform linux), the binary packaged for it; it links
# no simulator (tests/platform/linux/app checks its symbols). gimbal-fw-sim: the same firmware
# and command line on the simulated platform (--platform sim), for the host. Needs libgpiod for
# the board's encoders; both are skipped with the GPIO adapter when libgpiod-dev is missing.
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
# What both programs share: the command line, the config, the run's end, the report, systemd.
add_library(gimbal_fw_program STATIC fw_program.cpp service.cpp)
add_library(gimbal::fw_program ALIAS gimbal_fw_program)
target_include_directories(gimbal_fw_program PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gimbal_fw_program
  PUBLIC gimbal::fw_app gimbal::fw_config gimbal::capture_recorder gimbal::platform_clock
         gimbal::linux_realtime gimbal::platform_cli gimbal::platform_systemd
         gimbal::platform_store CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE gimbal::warnings)

add_executable(gimbal-fw board_main.cpp board_devices.cpp)
target_link_libraries(gimbal-fw PRIVATE gimbal::fw_program gimbal::platform_socketcan
  gimbal::platform_spidev gimbal::platform_gpiod gimbal::platform_pwm gimbal::warnings)

add_executable(gimbal-fw-sim sim_main.cpp)
target_link_libraries(gimbal-fw-sim PRIVATE gimbal::fw_program gimbal::lockstep
  gimbal::platform_socketcan gimbal::warnings)
# Installed and packaged by cmake/packaging.cmake (gimbal-fw only: the board's).
