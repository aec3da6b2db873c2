gimbal_add_test(core_no_heap_test SOURCES no_heap_test.cpp LIBS gimbal::estimator gimbal::control)
gimbal_count_allocations(core_no_heap_test)
