# tests/replay: gimbal-replay (tools/replay) on the committed captures of tests/data.
# replay_tests: the library (decoding, estimator replay, golden comparison, telemetry, retime).
# replay_golden_*: the CI comparison of the estimator's state history with the golden files
# (tools/regen-golden regenerates them when a change of behaviour is intended).
set(GIMBAL_TEST_DATA ${PROJECT_SOURCE_DIR}/tests/data)
gimbal_add_test(replay_tests SOURCES replay_test.cpp
  LIBS gimbal_replay gimbal_fw_config gimbal_lockstep gimbal_capture_recorder)
target_compile_definitions(replay_tests PRIVATE GIMBAL_TEST_DATA="${GIMBAL_TEST_DATA}")
foreach(cap paper_seed1_10s damaged_paper_4s)
  add_test(NAME replay_golden_${cap}
    COMMAND gimbal-replay estimator ${GIMBAL_TEST_DATA}/${cap}.log
            --golden ${GIMBAL_TEST_DATA}/${cap}.golden.csv --quiet)
endforeach()
