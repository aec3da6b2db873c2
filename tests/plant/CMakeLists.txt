# tests for plant
gimbal_add_test(plant_test
  SOURCES gravity_test.cpp lagrange_test.cpp kinematics_test.cpp energy_test.cpp
          base_reaction_test.cpp drive_train_test.cpp
  LIBS gimbal::plant)
# Against the controller's closed form (control/src/linear_model.cpp).
gimbal_add_test(plant_linearization_test SOURCES linearization_test.cpp LIBS gimbal::plant gimbal::control)
