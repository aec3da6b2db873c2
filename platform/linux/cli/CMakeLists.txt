# platform/linux/cli: one way for gimbal-fw, gimbal-sim and gimbal-replay to parse their
# command lines with CLI11 (every bad command line exits 2) and the number checks they share.
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
add_library(gimbal_platform_cli src/command_line.cpp src/number_checks.cpp)
add_library(gimbal::platform_cli ALIAS gimbal_platform_cli)
target_include_directories(gimbal_platform_cli PUBLIC include)
target_link_libraries(gimbal_platform_cli PUBLIC CLI11::CLI11 gimbal::driver_can PRIVATE fmt::fmt gimbal::warnings)
