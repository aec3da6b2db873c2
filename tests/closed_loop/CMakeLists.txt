gimbal_add_test(closed_loop_tests
  SOURCES acceptance_test.cpp runner_test.cpp los_metrics_test.cpp truth_figures_test.cpp
    verdict_test.cpp truth_plant_test.cpp warm_start_test.cpp correlated_ins_test.cpp
  LIBS gimbal::closed_loop)
gimbal_add_test(latency_compensation_tests
  SOURCES latency_compensation_test.cpp
  LIBS gimbal::closed_loop)
gimbal_add_test(motion_track_closed_loop_test
  SOURCES motion_track_closed_loop_test.cpp
  LIBS gimbal::closed_loop)
