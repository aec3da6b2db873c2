gimbal_add_test(lockstep_tests
  SOURCES firmware_loop_test.cpp firmware_modes_test.cpp
  LIBS gimbal_lockstep)
