# tests for tools/gimbal-tune: the tuning runs of a capture (counters, losses, refusals), and the
# identification of a run made through the firmware in lock-step (issue 15's figures).
gimbal_add_test(gimbal_tune_tests
  SOURCES tune_capture_test.cpp identify_lockstep_test.cpp
  LIBS gimbal::tune_app gimbal::lockstep gimbal::capture_recorder gimbal::driver_can)
