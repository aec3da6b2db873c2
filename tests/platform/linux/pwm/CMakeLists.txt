gimbal_add_test(linux_pwm_tests SOURCES pwm_torque_output_test.cpp LIBS gimbal::platform_pwm)
