add_library(gimbal_plant
  src/gimbal_dynamics.cpp
)
target_include_directories(gimbal_plant PUBLIC include)
target_link_libraries(gimbal_plant PUBLIC gimbal_control gimbal_estimator Eigen3::Eigen PRIVATE gimbal_warnings)
