gimbal_add_test(platform_store_tests SOURCES file_slots_test.cpp
  LIBS gimbal::platform_store gimbal::fw_store)
