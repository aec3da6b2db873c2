# firmware/recording: a CAN bus tap that copies every frame sent and received into a bounded
# lock-free queue, for a capture writer outside the real-time tasks (docs/tools/replay.md,
# "Recording").
# Portable core: no heap, no OS headers, no clock reads (the send time comes from the injected
# hal::MonotonicClock).
add_library(gimbal_fw_recording src/recording_can_bus.cpp)
add_library(gimbal::fw_recording ALIAS gimbal_fw_recording)
target_include_directories(gimbal_fw_recording PUBLIC include)
target_link_libraries(gimbal_fw_recording PUBLIC gimbal::hal PRIVATE gimbal::core_flags gimbal::warnings)
