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
add_library(gimbal::replay ALIAS gimbal_replay)
target_include_directories(gimbal_replay PUBLIC include)
target_link_libraries(gimbal_replay
  PUBLIC gimbal::capture gimbal::driver_can gimbal::fw_estimation gimbal::fw_app gimbal::estimator
         gimbal::closed_loop gimbal::scenario
  PRIVATE fmt::fmt gimbal::warnings)

add_executable(gimbal-replay src/main.cpp src/replay_options.cpp)
target_link_libraries(gimbal-replay PRIVATE gimbal::replay gimbal::fw_config gimbal::platform_clock
  gimbal::platform_cli gimbal::platform_process CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
  gimbal::warnings)
target_compile_definitions(gimbal-replay PRIVATE
  GIMBAL_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/gimbal-plot")
