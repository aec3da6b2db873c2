# tests/capture: the capture format (tools/capture). capture_tests: reader, writer, round trip.
# capture_interop_tests: python-can (Debian's python3-can under /usr/bin/python3) reads what
# the project writes and writes what the project reads; the project reads what can-utils'
# asc2log writes and log2asc reads what the project writes; python-can and log2asc open the
# committed captures and a recording with its metadata sidecar. A missing tool skips its test
# (GTEST_SKIP with the reason).
gimbal_add_test(capture_tests SOURCES capture_reader_test.cpp capture_writer_test.cpp
  capture_metadata_test.cpp LIBS gimbal::capture gimbal::capture_recorder)
gimbal_add_test(capture_interop_tests SOURCES capture_interop_test.cpp
  recorded_capture_interop_test.cpp
  LIBS gimbal::capture gimbal::capture_recorder gimbal::platform_process)
find_program(GIMBAL_ASC2LOG asc2log)
find_program(GIMBAL_LOG2ASC log2asc)
target_compile_definitions(capture_interop_tests PRIVATE
  GIMBAL_PYTHON3="/usr/bin/python3"
  GIMBAL_ASC2LOG="$<$<BOOL:${GIMBAL_ASC2LOG}>:${GIMBAL_ASC2LOG}>"
  GIMBAL_LOG2ASC="$<$<BOOL:${GIMBAL_LOG2ASC}>:${GIMBAL_LOG2ASC}>"
  GIMBAL_CAPTURE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  GIMBAL_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  GIMBAL_CAPTURE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
