# firmware/config: what the firmware needs to start (FirmwareConfig: the task rates, the models,
# the drivers' and the [firmware] section's settings) and validate(), its check. Below the
# parameter table (firmware/params walks it) and the app (which runs it). Portable core.
add_library(gimbal_firmware_config src/firmware_config.cpp)
add_library(gimbal::firmware_config ALIAS gimbal_firmware_config)
target_include_directories(gimbal_firmware_config PUBLIC include)
target_link_libraries(gimbal_firmware_config
  PUBLIC gimbal::fw_scheduler gimbal::fw_estimation gimbal::fw_guidance gimbal::fw_health
         gimbal::fw_tune gimbal::control gimbal::estimator gimbal::driver_dtg
         gimbal::driver_encoder gimbal::driver_can gimbal::hal
  PRIVATE gimbal::core_flags gimbal::warnings)
