gimbal_add_test(sim_dtg_tests SOURCES sim_dtg_device_test.cpp dtg_end_to_end_test.cpp
  LIBS gimbal_sim_dtg gimbal_driver_dtg)
