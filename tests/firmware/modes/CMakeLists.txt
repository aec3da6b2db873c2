gimbal_add_test(fw_modes_tests
  SOURCES mode_transitions_test.cpp mode_commands_test.cpp mode_requests_test.cpp
          mode_tune_test.cpp
  LIBS gimbal::fw_modes)
