gimbal_add_test(dtg_frame_tests SOURCES dtg_frame_test.cpp LIBS gimbal::driver_dtg)
gimbal_add_test(dtg_driver_tests SOURCES dtg_driver_startup_test.cpp dtg_driver_run_test.cpp
  dtg_driver_random_test.cpp
  LIBS gimbal::driver_dtg)
