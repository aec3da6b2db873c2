# tests/replay: gimbal-replay (tools/replay) on the committed captures of tests/data.
# replay_tests: the library (decoding, estimator replay, golden comparison, telemetry, retime),
# and against hostile or damaged input: the capture's clock (clock_offset_test), a replay that
# gives no estimate (replay_verdict_test), +-90 deg elevation (elevation_test), lost steps
# (lost_steps_test), golden row selection (state_history_test), the firmware's re-alignment after
# a divergence (divergence_test), the streaming replay (streaming_test: any chunking gives the
# in-memory replay's states, the clock finder decides as the batch rules did, memory does not
# grow with the capture).
# replay_golden_*: the CI comparison of the estimator's state history with the golden files
# (tools/regen-golden regenerates them when a change of behaviour is intended).
set(GIMBAL_TEST_DATA ${PROJECT_SOURCE_DIR}/tests/data)
gimbal_add_test(replay_tests SOURCES replay_test.cpp clock_offset_test.cpp replay_verdict_test.cpp
  elevation_test.cpp state_history_test.cpp lost_steps_test.cpp divergence_test.cpp
  streaming_test.cpp
  LIBS gimbal::replay gimbal::fw_config gimbal::lockstep gimbal::capture_recorder)
target_compile_definitions(replay_tests PRIVATE GIMBAL_TEST_DATA="${GIMBAL_TEST_DATA}")
foreach(cap paper_seed1_10s damaged_paper_4s)
  add_test(NAME replay_golden_${cap}
    COMMAND gimbal-replay estimator ${GIMBAL_TEST_DATA}/${cap}.log
            --golden ${GIMBAL_TEST_DATA}/${cap}.golden.csv --quiet)
endforeach()
# gimbal-replay's command line: exit 2 for every bad one (numbers, options that do not go
# together, captures that give no estimate), the --out folder never through a shell. In a
# cross build gimbal-replay runs under the toolchain's emulator (the trailing arguments).
foreach(case shell_out numbers exclusive statuses)
  add_test(NAME replay_command_line_${case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.sh $<TARGET_FILE:gimbal-replay>
            ${GIMBAL_TEST_DATA} ${case}
            "$<TARGET_PROPERTY:gimbal-replay,CROSSCOMPILING_EMULATOR>"
    COMMAND_EXPAND_LISTS)
endforeach()
