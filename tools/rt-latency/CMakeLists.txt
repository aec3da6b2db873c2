# tools/rt-latency: gimbal-rt-latency, the scheduler's wake-up lateness on CLOCK_MONOTONIC
# against cyclictest in the same run (docs/performance.md). Host Linux only.
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The testable part: latency histograms, the parser of cyclictest's histogram output and the
# phase plan of concurrent runs.
add_library(gimbal_rt_latency src/latency_histogram.cpp src/cyclictest_output.cpp
  src/phase_plan.cpp)
add_library(gimbal::rt_latency ALIAS gimbal_rt_latency)
target_include_directories(gimbal_rt_latency PUBLIC include)
target_link_libraries(gimbal_rt_latency PRIVATE fmt::fmt gimbal::estimator gimbal::warnings)

add_executable(gimbal-rt-latency src/main.cpp)
target_link_libraries(gimbal-rt-latency PRIVATE gimbal::rt_latency gimbal::fw_scheduler
  gimbal::platform_clock gimbal::linux_realtime CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  gimbal::warnings)
