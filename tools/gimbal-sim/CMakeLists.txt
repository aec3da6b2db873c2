find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(gimbal-sim main.cpp sim_options.cpp can_companion.cpp record_lockstep.cpp)
target_link_libraries(gimbal-sim PRIVATE gimbal_closed_loop gimbal_lockstep gimbal_capture_recorder
  gimbal_platform_socketcan gimbal_platform_cli gimbal_platform_process
  gimbal_platform_clock gimbal_sim_ins gimbal_driver_can nlohmann_json::nlohmann_json CLI11::CLI11
  fmt::fmt gimbal_warnings)
target_compile_definitions(gimbal-sim PRIVATE
  GIMBAL_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_sim.py")
