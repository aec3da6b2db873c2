# The gimbal plant: Newton-Euler dynamics of the two gimbals on the moving base, and RK4.
# Portable (the Cortex-M7 self-test links it).
add_library(gimbal_plant
  src/drive_train.cpp
  src/gimbal_dynamics.cpp
)
add_library(gimbal::plant ALIAS gimbal_plant)
target_include_directories(gimbal_plant PUBLIC include)
target_link_libraries(gimbal_plant PUBLIC gimbal::control gimbal::estimator Eigen3::Eigen
  PRIVATE gimbal::core_flags)
