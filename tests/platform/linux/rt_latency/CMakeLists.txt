gimbal_add_test(rt_latency_tests SOURCES cyclictest_output_test.cpp latency_histogram_test.cpp
                LIBS gimbal_rt_latency)
target_compile_definitions(rt_latency_tests PRIVATE
  GIMBAL_RT_LATENCY_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
