# Kernel-free tests of the SocketCAN adapter (error-frame decoding, open errors): normal ctest.
gimbal_add_test(linux_socketcan_unit_tests SOURCES socketcan_unit_test.cpp
  LIBS gimbal::platform_socketcan)

# socketcan_tests needs a vcan interface (GIMBAL_VCAN, default vcan0) and can-utils, and fails
# loudly without them, so it is NOT registered with ctest: tools/vcan/run-socketcan-tests runs
# it natively where the kernel has vcan, else inside a QEMU guest.
add_executable(socketcan_tests socketcan_vcan_test.cpp socketcan_interop_test.cpp)
target_link_libraries(socketcan_tests PRIVATE gimbal::platform_socketcan GTest::gtest
  GTest::gtest_main gimbal::warnings)
