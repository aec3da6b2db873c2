# gimbal_warnings: an interface target every project target links, so that one list of
# warnings applies everywhere. CI turns them into errors with GIMBAL_WARNINGS_AS_ERRORS.
add_library(gimbal_warnings INTERFACE)
add_library(gimbal::warnings ALIAS gimbal_warnings)
target_compile_options(gimbal_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
  -Wformat=2 -Wimplicit-fallthrough)
if(GIMBAL_WARNINGS_AS_ERRORS)
  target_compile_options(gimbal_warnings INTERFACE -Werror)
endif()

# gimbal_core_flags: what the portable core (estimator/, control/, later hal/, drivers/,
# firmware/) must also compile with on the board and on a bare-metal MCU.
add_library(gimbal_core_flags INTERFACE)
add_library(gimbal::core_flags ALIAS gimbal_core_flags)
target_compile_options(gimbal_core_flags INTERFACE -fno-exceptions -fno-rtti)
target_link_libraries(gimbal_core_flags INTERFACE gimbal::warnings)
