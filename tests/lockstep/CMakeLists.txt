gimbal_add_test(lockstep_tests
  SOURCES firmware_loop_test.cpp firmware_modes_test.cpp temperature_compensation_test.cpp
  LIBS gimbal::lockstep gimbal::sim_flash)
# The fault schedule: the injector on the simulated board, and every kind through the firmware.
gimbal_add_test(lockstep_fault_tests
  SOURCES fault_injector_test.cpp fault_schedule_run_test.cpp sim_board_stops_test.cpp
    sim_devices_test.cpp
  LIBS gimbal::lockstep)
