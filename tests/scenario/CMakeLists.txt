# Tests of the scenario, sensor models and configuration (platform/sim/models, platform/sim/scenario).
gimbal_add_test(scenario_random_test SOURCES random_test.cpp LIBS gimbal::scenario)
gimbal_add_test(scenario_noise_process_test SOURCES noise_process_test.cpp LIBS gimbal::scenario)
gimbal_add_test(scenario_sensors_test SOURCES sensors_test.cpp ins_real_errors_test.cpp
  LIBS gimbal::scenario)
gimbal_add_test(scenario_motion_test SOURCES motion_test.cpp LIBS gimbal::scenario)
gimbal_add_test(scenario_config_test SOURCES config_test.cpp config_roundtrip_test.cpp fault_config_test.cpp
  config_limits_test.cpp fault_config_errors_test.cpp
  LIBS gimbal::scenario)
gimbal_add_test(scenario_motion_track_test
  SOURCES motion_track_test.cpp motion_track_accuracy_test.cpp LIBS gimbal::scenario)
gimbal_count_allocations(scenario_motion_track_test)
