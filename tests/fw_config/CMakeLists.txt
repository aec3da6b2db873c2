gimbal_add_test(fw_config_tests SOURCES host_config_test.cpp firmware_limits_test.cpp
                LIBS gimbal::fw_config gimbal::scenario)
