# gimbal-sim as a process: its command line (exit statuses, number checks, options that do
# not go together, the seed range of a Monte Carlo, the --out folder kept from any shell), and
# its verdict on a run (a diverged filter, the elevation joint at 90 deg: exit 1).
if(NOT TARGET gimbal-sim)
  return()
endif()
foreach(case shell_out numbers exclusive seed_overflow statuses overlays)
  add_test(NAME gimbal_sim_command_line_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.sh $<TARGET_FILE:gimbal-sim> ${case}
                   "$<TARGET_PROPERTY:gimbal-sim,CROSSCOMPILING_EMULATOR>"
           COMMAND_EXPAND_LISTS)
  set_tests_properties(gimbal_sim_command_line_${case} PROPERTIES TIMEOUT 120)
endforeach()
add_test(NAME gimbal_sim_verdict
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verdict_test.sh $<TARGET_FILE:gimbal-sim>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data
                 "$<TARGET_PROPERTY:gimbal-sim,CROSSCOMPILING_EMULATOR>"
         COMMAND_EXPAND_LISTS)
set_tests_properties(gimbal_sim_verdict PROPERTIES TIMEOUT 300)
