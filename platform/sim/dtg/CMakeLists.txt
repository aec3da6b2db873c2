# platform/sim/dtg: the simulated two-axis DTG at byte level (host code).
add_library(gimbal_sim_dtg src/sim_dtg_device.cpp)
add_library(gimbal::sim_dtg ALIAS gimbal_sim_dtg)
target_include_directories(gimbal_sim_dtg PUBLIC include)
target_link_libraries(gimbal_sim_dtg PUBLIC gimbal::hal gimbal::driver_dtg gimbal::scenario Eigen3::Eigen
  PRIVATE gimbal::warnings)
