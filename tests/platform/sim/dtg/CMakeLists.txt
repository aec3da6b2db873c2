gimbal_add_test(sim_dtg_tests SOURCES sim_dtg_device_test.cpp sim_dtg_stats_test.cpp dtg_end_to_end_test.cpp
  LIBS gimbal::sim_dtg gimbal::driver_dtg)
