gimbal_add_test(fw_scheduler_tests
  SOURCES timing_stats_test.cpp scheduler_config_test.cpp scheduler_overrun_test.cpp
          scheduler_multirate_test.cpp
  LIBS gimbal::fw_scheduler)
