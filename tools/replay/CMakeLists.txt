# tools/replay: gimbal-replay, the lock-step replay of CAN captures (docs/tools/replay.md):
# the estimator again on a capture's INS frames and estimator inputs, and a capture's INS
# frames as the simulated vehicle motion. Host-only.
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(gimbal_replay
  src/capture_input.cpp
  src/clock_offset.cpp
  src/estimator_replay.cpp
  src/state_history.cpp
  src/telemetry.cpp
  src/retime.cpp
  src/motion_replay.cpp
)
target_include_directories(gimbal_replay PUBLIC include)
target_link_libraries(gimbal_replay
  PUBLIC gimbal_capture gimbal_driver_can gimbal_fw_estimation gimbal_fw_app gimbal_estimator
         gimbal_closed_loop gimbal_scenario
  PRIVATE fmt::fmt gimbal_warnings)

add_executable(gimbal-replay src/main.cpp src/replay_options.cpp)
target_link_libraries(gimbal-replay PRIVATE gimbal_replay gimbal_fw_config gimbal_platform_clock
  gimbal_platform_cli gimbal_platform_process CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
  gimbal_warnings)
target_compile_definitions(gimbal-replay PRIVATE
  GIMBAL_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/gimbal-plot")
