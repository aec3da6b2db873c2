# Without GPIO hardware (this machine's kernel has none): what can be checked is the error path.
if(TARGET gimbal_platform_gpiod)
  gimbal_add_test(gpiod_edge_source_tests SOURCES gpiod_edge_source_test.cpp LIBS gimbal::platform_gpiod)
  # gpiod_sim_tests needs a gpio-sim chip (GIMBAL_GPIO_SIM_*) and fails loudly without one, so it
  # is NOT registered with ctest: tools/vcan/run-socketcan-tests runs it in its QEMU guest.
  add_executable(gpiod_sim_tests gpiod_sim_test.cpp)
  target_link_libraries(gpiod_sim_tests PRIVATE gimbal::platform_gpiod gimbal::driver_encoder
    GTest::gtest GTest::gtest_main gimbal::warnings)
endif()
