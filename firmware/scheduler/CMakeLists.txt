# firmware/scheduler: the fixed-rate, multi-rate, deterministic loop (docs/firmware/scheduler.md).
# Portable core: no exceptions, no RTTI, no heap, no OS headers, no clock reads (time comes
# from the injected hal::MonotonicClock and hal::TickWaiter).
add_library(gimbal_fw_scheduler
  src/timing_stats.cpp
  src/scheduler.cpp
)
add_library(gimbal::fw_scheduler ALIAS gimbal_fw_scheduler)
target_include_directories(gimbal_fw_scheduler PUBLIC include)
target_link_libraries(gimbal_fw_scheduler PUBLIC gimbal::hal PRIVATE gimbal::core_flags)
