gimbal_add_test(core_no_heap_test SOURCES no_heap_test.cpp LIBS gimbal_estimator gimbal_control)
target_link_options(core_no_heap_test PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
