# tests for firmware/guidance
gimbal_add_test(fw_guidance_tests
  SOURCES guidance_laws_test.cpp guidance_status_test.cpp guidance_hold_sim_test.cpp
          guidance_cage_slew_test.cpp
  LIBS gimbal::fw_guidance)
gimbal_add_test(fw_guidance_no_heap_test SOURCES guidance_no_heap_test.cpp LIBS gimbal::fw_guidance)
gimbal_count_allocations(fw_guidance_no_heap_test)
