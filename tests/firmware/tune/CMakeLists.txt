gimbal_add_test(fw_tune_tests SOURCES tuning_run_test.cpp LIBS gimbal::fw_tune)
