add_library(gimbal_estimator
  src/ekf.cpp
  src/ekf_ins_error.cpp
  src/warm_start.cpp
)
add_library(gimbal::estimator ALIAS gimbal_estimator)
target_include_directories(gimbal_estimator PUBLIC include)
target_link_libraries(gimbal_estimator PUBLIC Eigen3::Eigen PRIVATE gimbal::core_flags)
