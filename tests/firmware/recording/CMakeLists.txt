# The CAN recording tap (firmware/recording) and its writer (tools/capture recorder).
gimbal_add_test(fw_recording_tests SOURCES recording_test.cpp
  LIBS gimbal_fw_recording gimbal_capture_recorder gimbal_sim_can gimbal_sim_clock)
