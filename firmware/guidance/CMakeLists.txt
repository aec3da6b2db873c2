# Guidance: the stabilizer's inertial-rate set-points for STABILIZE, HOLD, SLEW and CAGE
# (docs/firmware/guidance.md). Portable core.
add_library(gimbal_fw_guidance
  src/guidance.cpp
)
add_library(gimbal::fw_guidance ALIAS gimbal_fw_guidance)
target_include_directories(gimbal_fw_guidance PUBLIC include)
target_link_libraries(gimbal_fw_guidance PUBLIC gimbal::estimator Eigen3::Eigen
                      PRIVATE gimbal::core_flags gimbal::warnings)
