# platform/mcu: the Cortex-M7 bare-metal platform (docs/mcu.md). board/ (startup, linker
# script, semihosting, SysTick clock) only in the bare-metal build; selftest/ in both, so that
# the host build prints the summary the image is compared with.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_subdirectory(board)
endif()
add_subdirectory(selftest)
