gimbal_add_test(linux_cli_tests SOURCES command_line_test.cpp number_checks_test.cpp
                LIBS gimbal::platform_cli)
