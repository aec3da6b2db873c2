# The INS input: the samples the CAN receiver assembled, their freshness, the queue of
# attitudes for the estimator step, and an INS_Rates2 that arrives a tick late.
add_library(gimbal_fw_ins src/ins_input.cpp)
add_library(gimbal::fw_ins ALIAS gimbal_fw_ins)
target_include_directories(gimbal_fw_ins PUBLIC include)
target_link_libraries(gimbal_fw_ins PUBLIC gimbal::fw_estimation gimbal::driver_can gimbal::estimator
  PRIVATE gimbal::core_flags gimbal::warnings)
