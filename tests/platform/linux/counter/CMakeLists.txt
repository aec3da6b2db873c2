gimbal_add_test(sysfs_counter_tests SOURCES sysfs_counter_test.cpp
  LIBS gimbal::platform_counter gimbal::driver_encoder)
