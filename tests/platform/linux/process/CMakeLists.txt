# run_program against real programs: /bin/true, /bin/false, /bin/sh, and argv_echo.sh, which
# writes the arguments it received to a file so the test sees them byte for byte.
gimbal_add_test(linux_process_tests SOURCES run_program_test.cpp LIBS gimbal::platform_process)
target_compile_definitions(linux_process_tests PRIVATE
  ARGV_ECHO="${CMAKE_CURRENT_SOURCE_DIR}/argv_echo.sh")
