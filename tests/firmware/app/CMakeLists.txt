gimbal_add_test(firmware_app_tests
  SOURCES firmware_app_test.cpp firmware_safety_test.cpp firmware_params_test.cpp
    stall_error_test.cpp firmware_param_can_test.cpp firmware_warm_start_test.cpp
  LIBS gimbal::lockstep gimbal::fw_app gimbal::sim_flash)
gimbal_add_test(firmware_no_heap_test
  SOURCES no_heap_test.cpp
  LIBS gimbal::lockstep gimbal::fw_app)
gimbal_count_allocations(firmware_no_heap_test)
