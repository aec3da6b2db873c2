add_library(gimbal_control
  src/linear_model.cpp
  src/pole_matching.cpp
  src/stabilizer.cpp
)
target_include_directories(gimbal_control PUBLIC include)
target_link_libraries(gimbal_control PUBLIC Eigen3::Eigen PRIVATE gimbal_core_flags)
