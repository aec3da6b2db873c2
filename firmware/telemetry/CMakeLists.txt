# The telemetry publisher: the GMB_Tlm* frames at the telemetry rate and the estimator-input
# frames (GMB_Est*) at every estimator step.
add_library(gimbal_fw_telemetry src/telemetry_publisher.cpp)
add_library(gimbal::fw_telemetry ALIAS gimbal_fw_telemetry)
target_include_directories(gimbal_fw_telemetry PUBLIC include)
target_link_libraries(gimbal_fw_telemetry
  PUBLIC gimbal::driver_can gimbal::hal gimbal::estimator gimbal::control gimbal::fw_health
         gimbal::fw_scheduler
  PRIVATE gimbal::core_flags gimbal::warnings)
