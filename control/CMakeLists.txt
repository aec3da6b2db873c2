add_library(gimbal_control
  src/excitation.cpp
  src/linear_model.cpp
  src/notch_filter.cpp
  src/pole_matching.cpp
  src/stabilizer.cpp
)
add_library(gimbal::control ALIAS gimbal_control)
target_include_directories(gimbal_control PUBLIC include)
target_link_libraries(gimbal_control PUBLIC Eigen3::Eigen PRIVATE gimbal::core_flags)
