# tests for tools/tune: the frequency responses (open and closed loop), the plant fit and the
# loop margins on synthetic runs (tune_simulation.hpp), and every refusal.
gimbal_add_test(tune_tests
  SOURCES frequency_response_test.cpp closed_loop_test.cpp plant_fit_test.cpp
          two_mass_fit_test.cpp margins_test.cpp refusals_test.cpp
          accuracy_test.cpp design_test.cpp
  LIBS gimbal::tune gimbal::config)
