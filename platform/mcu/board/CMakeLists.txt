# platform/mcu/board: QEMU mps2-an500 (Cortex-M7) support: vector table and reset, the linker
# script, semihosting console and exit, _sbrk that refuses after start-up, the SysTick clock.
# An OBJECT library, so that the vector table and the handlers are always linked.
add_library(gimbal_mcu_board OBJECT
  src/startup.cpp
  src/semihosting.cpp
  src/syscalls.cpp
  src/systick_clock.cpp
)
add_library(gimbal::mcu_board ALIAS gimbal_mcu_board)
target_include_directories(gimbal_mcu_board PUBLIC include)
target_link_libraries(gimbal_mcu_board PUBLIC gimbal::hal gimbal::estimator PRIVATE gimbal::core_flags)
target_link_options(gimbal_mcu_board INTERFACE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
set_property(TARGET gimbal_mcu_board APPEND PROPERTY
  INTERFACE_LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)
