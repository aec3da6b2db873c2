# The estimation task's fusion layer: INS latency compensation on a delayed horizon and the
# INS-gap rule around the attitude and bias EKF (docs/firmware/estimation.md).
add_library(gimbal_fw_estimation
  src/fusion_estimator.cpp
  src/estimator_step.cpp
  src/bias_record.cpp
  src/temperature_model.cpp
)
add_library(gimbal::fw_estimation ALIAS gimbal_fw_estimation)
target_include_directories(gimbal_fw_estimation PUBLIC include)
target_link_libraries(gimbal_fw_estimation
  PUBLIC gimbal::estimator gimbal::fw_health gimbal::fw_containers
  PRIVATE gimbal::core_flags gimbal::warnings)
