# The inner-loop step: eq. (4), the rate increment for the estimator, the bias correction,
# the joint rates, guidance and the PI stabilizer with dynamic inversion.
add_library(gimbal_fw_inner_loop src/inner_loop_step.cpp)
add_library(gimbal::fw_inner_loop ALIAS gimbal_fw_inner_loop)
target_include_directories(gimbal_fw_inner_loop PUBLIC include)
target_link_libraries(gimbal_fw_inner_loop
  PUBLIC gimbal::fw_estimation gimbal::fw_guidance gimbal::fw_ins gimbal::control gimbal::estimator
  PRIVATE gimbal::core_flags gimbal::warnings)
