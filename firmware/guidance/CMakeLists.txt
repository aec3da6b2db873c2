# Guidance: the stabilizer's inertial-rate set-points for STABILIZE, HOLD, SLEW and CAGE
# (docs/firmware/guidance.md). Portable core.
add_library(gimbal_fw_guidance
  src/guidance.cpp
)
target_include_directories(gimbal_fw_guidance PUBLIC include)
target_link_libraries(gimbal_fw_guidance PUBLIC gimbal_estimator Eigen3::Eigen
                      PRIVATE gimbal_core_flags gimbal_warnings)
