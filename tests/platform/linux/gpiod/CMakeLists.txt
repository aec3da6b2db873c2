# Without GPIO hardware (no gpio-sim here): what can be checked is the error path.
if(TARGET gimbal_platform_gpiod)
  gimbal_add_test(gpiod_edge_source_tests SOURCES gpiod_edge_source_test.cpp LIBS gimbal::platform_gpiod)
endif()
