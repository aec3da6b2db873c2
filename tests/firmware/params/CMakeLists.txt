gimbal_add_test(fw_params_tests SOURCES param_table_test.cpp param_blob_test.cpp LIBS gimbal::fw_params gimbal::config gimbal::fw_config)
