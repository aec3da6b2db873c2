gimbal_add_test(rt_latency_tests SOURCES cyclictest_output_test.cpp latency_histogram_test.cpp
                phase_plan_test.cpp
                LIBS gimbal::rt_latency)
target_compile_definitions(rt_latency_tests PRIVATE
  GIMBAL_RT_LATENCY_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The tool itself with the real cyclictest (host builds only: under qemu-user the tool would
# spawn the host's cyclictest).
if(TARGET gimbal-rt-latency AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME rt_latency_concurrent_run
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/concurrent_run_test.py
                   $<TARGET_FILE:gimbal-rt-latency>)
  set_tests_properties(rt_latency_concurrent_run PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  add_test(NAME rt_latency_cyclictest_alignment
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cyclictest_alignment_test.py)
  set_tests_properties(rt_latency_cyclictest_alignment PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
endif()
