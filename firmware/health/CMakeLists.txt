# firmware/health: the health monitor (docs/firmware/health.md). Portable core.
add_library(gimbal_fw_health
  src/health_monitor.cpp
)
target_include_directories(gimbal_fw_health PUBLIC include)
target_link_libraries(gimbal_fw_health PUBLIC gimbal_estimator gimbal_hal
  PRIVATE gimbal_core_flags gimbal_warnings)
