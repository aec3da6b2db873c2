gimbal_add_test(linux_realtime_tests SOURCES realtime_test.cpp LIBS gimbal::linux_realtime)
