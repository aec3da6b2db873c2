# platform/sim/can: the simulated CAN bus, its filters and fault injection, and the CAN
# receiver driven through it.
gimbal_add_test(sim_can_bus_test SOURCES sim_can_bus_test.cpp LIBS gimbal::sim_can)
gimbal_add_test(sim_can_faults_test SOURCES sim_can_faults_test.cpp sim_can_schedule_test.cpp LIBS gimbal::sim_can gimbal::driver_can)
