gimbal_add_test(closed_loop_tests
  SOURCES acceptance_test.cpp runner_test.cpp los_metrics_test.cpp
  LIBS gimbal_closed_loop)
