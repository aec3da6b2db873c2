# tools/capture: the CAN capture format (can-utils candump log files): reader and writer.
# Host-only (docs/protocols/capture.md). frame.cpp and reader.cpp do not include the hal, so
# the fuzzer (fuzz/capture) compiles them alone.
add_library(gimbal_capture src/frame.cpp src/reader.cpp src/writer.cpp src/metadata.cpp)
add_library(gimbal::capture ALIAS gimbal_capture)
target_include_directories(gimbal_capture PUBLIC include)
target_link_libraries(gimbal_capture PUBLIC gimbal::hal PRIVATE gimbal::warnings)

# The recorder: the writer side of firmware/recording's tap (a thread, or drained between ticks).
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
add_library(gimbal_capture_recorder src/recorder.cpp src/file_recording.cpp)
add_library(gimbal::capture_recorder ALIAS gimbal_capture_recorder)
target_link_libraries(gimbal_capture_recorder PUBLIC gimbal::capture gimbal::fw_recording Threads::Threads
  PRIVATE fmt::fmt gimbal::warnings)
