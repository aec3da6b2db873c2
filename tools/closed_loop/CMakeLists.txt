find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
add_library(gimbal_closed_loop
  src/closed_loop.cpp
  src/los_metrics.cpp
  src/monte_carlo.cpp
  src/report.cpp
)
target_include_directories(gimbal_closed_loop PUBLIC include)
target_link_libraries(gimbal_closed_loop
  PUBLIC gimbal_scenario gimbal_plant gimbal_control gimbal_estimator nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE gimbal_warnings)
