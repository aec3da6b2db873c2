# The portable steps of the firmware application: EstimatorStep, InsInput, InnerLoopStep and
# TelemetryPublisher, each against its own contract (the firmware tests cover them together).
gimbal_add_test(fw_steps_tests
  SOURCES estimator_step_test.cpp fixed_ring_test.cpp ins_input_test.cpp inner_loop_step_test.cpp
          telemetry_publisher_test.cpp
  LIBS gimbal::fw_estimation gimbal::fw_ins gimbal::fw_inner_loop gimbal::fw_telemetry
       gimbal::fw_health gimbal::fw_scheduler gimbal::driver_can gimbal::control
       gimbal::sim_can)
