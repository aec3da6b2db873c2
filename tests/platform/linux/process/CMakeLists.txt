# run_program against real programs: /bin/true, /bin/false, /bin/sh, and argv_echo (below),
# which writes the arguments it received to a file so the test sees them byte for byte.
add_executable(process_test_argv_echo argv_echo.cpp)
target_link_libraries(process_test_argv_echo PRIVATE gimbal_warnings)
gimbal_add_test(linux_process_tests SOURCES run_program_test.cpp LIBS gimbal_platform_process)
target_compile_definitions(linux_process_tests PRIVATE
  ARGV_ECHO="$<TARGET_FILE:process_test_argv_echo>")
add_dependencies(linux_process_tests process_test_argv_echo)
