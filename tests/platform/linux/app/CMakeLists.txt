# gimbal-fw as a process: a [board] naming a missing device stops the start, naming it, before
# any tick (one test per device kind); the systemd notifications of a real run and the run's
# end (on the simulated platform, gimbal-fw-sim); the board's binary links no simulator. In a cross
# build gimbal-fw runs under the toolchain's emulator (qemu-user), passed as the scripts'
# trailing arguments (empty on the host), as tests/drivers/can does.
if(NOT TARGET gimbal-fw)
  return()
endif()
foreach(kind can spi gpio_chip gpio_line pwm_chip pwm_channel all)
  add_test(NAME gimbal_fw_missing_${kind}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/missing_device_test.sh $<TARGET_FILE:gimbal-fw> ${kind}
                   "$<TARGET_PROPERTY:gimbal-fw,CROSSCOMPILING_EMULATOR>"
           COMMAND_EXPAND_LISTS)
  # 77: the case cannot be built on this machine (a GPIO line needs an existing chip).
  set_tests_properties(gimbal_fw_missing_${kind} PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
endforeach()
add_test(NAME gimbal_fw_sd_notify
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sd_notify_run_test.py $<TARGET_FILE:gimbal-fw-sim>
                 "$<TARGET_PROPERTY:gimbal-fw-sim,CROSSCOMPILING_EMULATOR>"
         COMMAND_EXPAND_LISTS)
set_tests_properties(gimbal_fw_sd_notify PROPERTIES TIMEOUT 60)
# --duration and SIGINT honoured within 100 ms on a host too slow for the loop (which must be
# SAFE), every health counter in the report, bad numbers refused with exit 2.
add_test(NAME gimbal_fw_run_end
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_end_test.py $<TARGET_FILE:gimbal-fw-sim>
                 "$<TARGET_PROPERTY:gimbal-fw-sim,CROSSCOMPILING_EMULATOR>"
         COMMAND_EXPAND_LISTS)
# RUN_SERIAL: the latency it bounds is one tick of a deliberately slow loop, and a test sharing
# the core doubles that tick (under qemu-aarch64 and ctest -j2: 115 ms once, against 3-78 ms
# alone); the 100-ms limit is the firmware's, not the neighbour's.
set_tests_properties(gimbal_fw_run_end PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
# --param-store: an empty store, a saved record loaded by the next run, a corrupt store reported
# and run past (docs/firmware/parameters.md, "Saved"), bad store options exit 2.
add_test(NAME gimbal_fw_param_store
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/param_store_run_test.py $<TARGET_FILE:gimbal-fw-sim>
                 "$<TARGET_PROPERTY:gimbal-fw-sim,CROSSCOMPILING_EMULATOR>"
         COMMAND_EXPAND_LISTS)
set_tests_properties(gimbal_fw_param_store PROPERTIES TIMEOUT 240)
# The board's gimbal-fw links no simulator (its symbols, read with the toolchain's nm).
if(TARGET gimbal-fw-sim)
  add_test(NAME gimbal_fw_board_links_no_simulator
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/board_binary_symbols_test.sh ${CMAKE_NM}
                   $<TARGET_FILE:gimbal-fw> $<TARGET_FILE:gimbal-fw-sim>)
endif()
# The board's binary refuses the simulated platform, naming the program that has it.
add_test(NAME gimbal_fw_board_refuses_the_simulated_platform
         COMMAND $<TARGET_PROPERTY:gimbal-fw,CROSSCOMPILING_EMULATOR> $<TARGET_FILE:gimbal-fw>
                 --platform sim --duration 1
         COMMAND_EXPAND_LISTS)
set_tests_properties(gimbal_fw_board_refuses_the_simulated_platform PROPERTIES
  PASS_REGULAR_EXPRESSION "--platform sim is the program gimbal-fw-sim")
