gimbal_add_test(linux_clock_tests SOURCES monotonic_clock_test.cpp LIBS gimbal::platform_clock)
gimbal_add_test(linux_tick_waiter_tests SOURCES tick_waiter_test.cpp
                LIBS gimbal::platform_clock gimbal::fw_scheduler)
