# tests/soak: the fault soak (issue 13): random fault schedules from seeds through the firmware
# in lock-step, the invariants checked at every tick (docs/firmware/faults.md, "Soak").
find_package(fmt REQUIRED)
add_library(gimbal_soak STATIC soak_schedule.cpp soak_invariants.cpp soak_observe.cpp
  soak_run.cpp)
add_library(gimbal::soak ALIAS gimbal_soak)
target_include_directories(gimbal_soak PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gimbal_soak PUBLIC gimbal::lockstep fmt::fmt PRIVATE gimbal::warnings)

gimbal_add_test(soak_support_test
  SOURCES soak_invariants_test.cpp soak_checks_test.cpp soak_schedule_test.cpp
  LIBS gimbal::soak)
gimbal_add_test(fault_soak_test SOURCES fault_soak_test.cpp LIBS gimbal::soak)
