# firmware/health: the health monitor (docs/firmware/health.md). Portable core.
add_library(gimbal_fw_health
  src/health_monitor.cpp
)
add_library(gimbal::fw_health ALIAS gimbal_fw_health)
target_include_directories(gimbal_fw_health PUBLIC include)
target_link_libraries(gimbal_fw_health PUBLIC gimbal::estimator gimbal::hal gimbal::driver_can
  PRIVATE gimbal::core_flags gimbal::warnings)
