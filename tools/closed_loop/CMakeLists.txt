find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
add_library(gimbal_closed_loop
  src/closed_loop.cpp
  src/los_metrics.cpp
  src/monte_carlo.cpp
  src/report.cpp
  src/truth_figures.cpp
  src/verdict.cpp
  src/driver_loop.cpp
)
target_include_directories(gimbal_closed_loop PUBLIC include)
target_link_libraries(gimbal_closed_loop
  PUBLIC gimbal_scenario gimbal_plant gimbal_control gimbal_estimator gimbal_fw_estimation nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE gimbal_warnings)
# The run through platform/sim and the real drivers (driver_loop.hpp).
target_link_libraries(gimbal_closed_loop
  PUBLIC gimbal_driver_dtg gimbal_driver_encoder gimbal_driver_can gimbal_hal
  PRIVATE gimbal_sim_dtg gimbal_sim_encoder gimbal_sim_can gimbal_sim_ins gimbal_sim_clock
    gimbal_sim_torque)
