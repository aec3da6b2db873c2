# fuzz/replay: the replay's capture-to-estimator path (tools/replay: load_capture,
# find_clock_offset, replay_estimator). gimbal_replay also holds the motion replay, which brings
# the closed-loop runner's library into the build (only what the estimator replay uses is
# linked in; a library of the estimator replay alone would save building it).
gimbal_add_fuzzer(replay_estimator_fuzz SOURCES replay_estimator_fuzz.cpp MIN_CLANG 16
  LIBRARIES gimbal_replay gimbal_capture gimbal_fw_app gimbal_driver_can)
