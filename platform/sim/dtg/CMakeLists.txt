# platform/sim/dtg: the simulated two-axis DTG at byte level (host code).
add_library(gimbal_sim_dtg src/sim_dtg_device.cpp)
target_include_directories(gimbal_sim_dtg PUBLIC include)
target_link_libraries(gimbal_sim_dtg PUBLIC gimbal_hal gimbal_driver_dtg gimbal_scenario Eigen3::Eigen
  PRIVATE gimbal_warnings)
