gimbal_add_test(estimator_tests
  SOURCES rotation_test.cpp units_test.cpp roll_rate_test.cpp dcm_propagation_test.cpp discretization_test.cpp
          ekf_sign_test.cpp ekf_consistency_test.cpp ekf_attitude_only_test.cpp
          ekf_elevation_singularity_test.cpp warm_start_test.cpp ekf_ins_error_test.cpp
  LIBS gimbal::estimator)
