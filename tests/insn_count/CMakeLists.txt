# tools/run-insn-count on this build (docs/performance.md, "Instructions per call"): the
# insn_marks plugin under qemu user mode must count the 2-instruction calibration loop exactly,
# match every mark and see 200 calls of each bare section, and the marked self-test must pass.
# Not in the sanitizer build: ASan's shadow memory does not map under qemu user mode.
if(NOT GIMBAL_SANITIZE)
  add_test(NAME insn_count_plugin
    COMMAND ${PROJECT_SOURCE_DIR}/tools/run-insn-count ${CMAKE_BINARY_DIR})
  set_tests_properties(insn_count_plugin PROPERTIES
    ENVIRONMENT GIMBAL_INSN_OUT=${CMAKE_CURRENT_BINARY_DIR}/out
    TIMEOUT 300)
endif()
