# The CAN recording tap (firmware/recording) and its writer (tools/capture recorder).
gimbal_add_test(fw_recording_tests SOURCES recording_test.cpp
  LIBS gimbal::fw_recording gimbal::capture_recorder gimbal::sim_can gimbal::sim_clock)
