# firmware/app: the application (docs/firmware/app.md): drivers, estimator, guidance, modes,
# health and telemetry wired into the scheduler's tasks. Portable core.
add_library(gimbal_fw_app
  src/firmware.cpp
  src/firmware_config.cpp
)
target_include_directories(gimbal_fw_app PUBLIC include)
target_link_libraries(gimbal_fw_app
  PUBLIC gimbal_fw_scheduler gimbal_fw_estimation gimbal_fw_guidance gimbal_fw_modes
         gimbal_fw_health gimbal_control gimbal_driver_dtg gimbal_driver_encoder gimbal_driver_can
         gimbal_hal
  PRIVATE gimbal_core_flags gimbal_warnings)
