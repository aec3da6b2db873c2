# tests for tools/gimbal-param: the client against the firmware on the simulated board (every
# operation, a lost answer asked again, dump and load round trips) and the dump's format.
gimbal_add_test(gimbal_param_tests
  SOURCES param_client_test.cpp param_file_test.cpp
  LIBS gimbal::param_client gimbal::lockstep gimbal::fw_app)
if(TARGET gimbal-param)
  add_test(NAME gimbal_param_command_line
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.sh $<TARGET_FILE:gimbal-param>
                   "$<TARGET_PROPERTY:gimbal-param,CROSSCOMPILING_EMULATOR>"
           COMMAND_EXPAND_LISTS)
endif()
