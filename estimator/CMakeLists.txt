add_library(gimbal_estimator
  src/ekf.cpp
)
target_include_directories(gimbal_estimator PUBLIC include)
target_link_libraries(gimbal_estimator PUBLIC Eigen3::Eigen PRIVATE gimbal_core_flags)
