# tests for control
gimbal_add_test(control_tests
  SOURCES linear_model_test.cpp pole_matching_test.cpp stabilizer_test.cpp
          closed_loop_step_test.cpp anti_windup_test.cpp notch_filter_test.cpp
          stabilizer_notch_test.cpp excitation_test.cpp
  LIBS gimbal::control)
# rotation.hpp (header-only) gives the first-principles check the project's R2/R3 convention.
target_include_directories(control_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../estimator/include)
