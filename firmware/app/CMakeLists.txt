# firmware/app: the application (docs/firmware/app.md): drivers, estimator, guidance, modes,
# health and telemetry wired into the scheduler's tasks. Portable core.
add_library(gimbal_fw_app
  src/firmware.cpp
  src/firmware_store.cpp
  src/param_link.cpp
  src/param_service.cpp
  src/stall_error.cpp
  src/start_error.cpp
)
add_library(gimbal::fw_app ALIAS gimbal_fw_app)
target_include_directories(gimbal_fw_app PUBLIC include)
target_link_libraries(gimbal_fw_app
  PUBLIC gimbal::firmware_config gimbal::fw_scheduler gimbal::fw_estimation gimbal::fw_guidance gimbal::fw_modes
         gimbal::fw_ins gimbal::fw_inner_loop gimbal::fw_telemetry
         gimbal::fw_health gimbal::fw_tune gimbal::fw_params gimbal::fw_store gimbal::control gimbal::driver_dtg gimbal::driver_encoder gimbal::driver_can
         gimbal::hal
  PRIVATE gimbal::core_flags gimbal::warnings)
