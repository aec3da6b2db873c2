gimbal_add_test(fw_estimation_tests
  SOURCES fusion_estimator_test.cpp fusion_gap_test.cpp bias_record_test.cpp
    temperature_model_test.cpp
  LIBS gimbal::fw_estimation)
