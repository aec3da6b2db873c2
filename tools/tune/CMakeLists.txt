# tools/tune: the identification math behind a future `gimbal-tune identify`: Welch-averaged
# frequency responses from a tuning run's torque and gyro rate (open loop, or closed loop with
# an excitation added at the plant input), a parametric fit of one axis's plant (inertia,
# friction, delay, resonances) and the margins of an open loop. Host-only.
find_package(fmt REQUIRED)
add_library(gimbal_tune
  src/welch.cpp
  src/frequency_response.cpp
  src/plant_model.cpp
  src/rigid_estimate.cpp
  src/resonance_peaks.cpp
  src/levenberg_marquardt.cpp
  src/plant_fit.cpp
  src/margins.cpp
  src/accuracy.cpp
  src/accuracy_spec.cpp
  src/design.cpp
  src/design_loop.cpp
  src/design_overlay.cpp
)
add_library(gimbal::tune ALIAS gimbal_tune)
target_include_directories(gimbal_tune PUBLIC include PRIVATE src)
target_link_libraries(gimbal_tune PRIVATE Eigen3::Eigen fmt::fmt gimbal::warnings)
# The loop design (design.hpp) evaluates the stabilizer's own PI and notches and checks its
# config overlay with the config's validator.
target_link_libraries(gimbal_tune PUBLIC gimbal::control gimbal::config)
