find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
add_executable(gimbal-sim main.cpp)
target_link_libraries(gimbal-sim PRIVATE gimbal_closed_loop CLI11::CLI11 fmt::fmt gimbal_warnings)
target_compile_definitions(gimbal-sim PRIVATE
  GIMBAL_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_sim.py")
