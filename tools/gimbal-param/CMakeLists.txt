# gimbal-param: the parameters of a running gimbal over SocketCAN (docs/tools/gimbal-param.md).
# The client (param_client) and the file format (param_file) are a library, so that the tests
# drive them against the firmware on the simulated board.
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
add_library(gimbal_param_client param_client.cpp param_file.cpp)
add_library(gimbal::param_client ALIAS gimbal_param_client)
target_include_directories(gimbal_param_client PUBLIC .)
target_link_libraries(gimbal_param_client
  PUBLIC gimbal::driver_can
  PRIVATE gimbal::fw_params gimbal::config fmt::fmt gimbal::warnings)
add_executable(gimbal-param main.cpp socketcan_transport.cpp)
target_link_libraries(gimbal-param PRIVATE gimbal::param_client gimbal::config
  gimbal::platform_socketcan gimbal::platform_clock gimbal::platform_cli CLI11::CLI11 fmt::fmt
  gimbal::warnings)
