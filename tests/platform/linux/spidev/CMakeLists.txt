gimbal_add_test(linux_spidev_tests SOURCES spidev_device_test.cpp LIBS gimbal::platform_spidev)
