find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
add_library(gimbal_closed_loop
  src/closed_loop.cpp
  src/los_metrics.cpp
  src/monte_carlo.cpp
  src/report.cpp
  src/truth_figures.cpp
  src/verdict.cpp
)
add_library(gimbal::closed_loop ALIAS gimbal_closed_loop)
target_include_directories(gimbal_closed_loop PUBLIC include)
target_link_libraries(gimbal_closed_loop
  PUBLIC gimbal::scenario gimbal::plant gimbal::control gimbal::estimator gimbal::fw_estimation gimbal::fw_inner_loop nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE gimbal::warnings)

