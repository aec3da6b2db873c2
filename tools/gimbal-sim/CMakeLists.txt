find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(gimbal-sim main.cpp sim_options.cpp can_companion.cpp record_lockstep.cpp)
target_link_libraries(gimbal-sim PRIVATE gimbal::closed_loop gimbal::lockstep gimbal::capture_recorder
  gimbal::platform_socketcan gimbal::platform_cli gimbal::platform_process
  gimbal::platform_clock gimbal::sim_ins gimbal::driver_can nlohmann_json::nlohmann_json CLI11::CLI11
  fmt::fmt gimbal::warnings)
target_compile_definitions(gimbal-sim PRIVATE
  GIMBAL_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_sim.py")
