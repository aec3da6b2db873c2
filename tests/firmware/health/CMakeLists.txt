gimbal_add_test(fw_health_tests
  SOURCES health_ins_test.cpp health_sensors_test.cpp health_est_can_test.cpp
          health_encoder_reference_test.cpp health_counters_test.cpp
  LIBS gimbal::fw_health)
