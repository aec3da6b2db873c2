# tests for tools/gimbal-tune: the tuning runs of a capture (counters, losses, refusals), and the
# identification of a run made through the firmware in lock-step (issue 15's figures).
gimbal_add_test(gimbal_tune_tests
  SOURCES tune_capture_test.cpp identify_lockstep_test.cpp autotune_lockstep_test.cpp
  LIBS gimbal::tune_app gimbal::tune gimbal::lockstep gimbal::closed_loop gimbal::capture_recorder gimbal::driver_can)
if(TARGET gimbal-tune AND TARGET gimbal-sim)
  add_test(NAME gimbal_tune_command_line
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.sh $<TARGET_FILE:gimbal-tune>
                   $<TARGET_FILE:gimbal-sim> "$<TARGET_PROPERTY:gimbal-tune,CROSSCOMPILING_EMULATOR>"
           COMMAND_EXPAND_LISTS)
  set_tests_properties(gimbal_tune_command_line PROPERTIES TIMEOUT 300)
endif()
