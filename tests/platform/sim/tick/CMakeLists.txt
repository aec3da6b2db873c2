gimbal_add_test(sim_tick_tests SOURCES sim_tick_waiter_test.cpp sim_cpu_stall_test.cpp LIBS gimbal::sim_tick gimbal::fw_scheduler)
