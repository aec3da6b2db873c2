gimbal_add_test(encoder_decoder_tests
  SOURCES quadrature_table_test.cpp quadrature_channel_test.cpp quadrature_uncertainty_test.cpp
  LIBS gimbal::driver_encoder)
gimbal_add_test(encoder_driver_sim_tests
  SOURCES encoder_driver_sim_test.cpp encoder_driver_fault_test.cpp
  LIBS gimbal::driver_encoder gimbal::sim_encoder)
