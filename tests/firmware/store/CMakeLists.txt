gimbal_add_test(fw_store_tests SOURCES param_store_test.cpp pending_write_test.cpp
  LIBS gimbal::fw_store gimbal::sim_flash)
