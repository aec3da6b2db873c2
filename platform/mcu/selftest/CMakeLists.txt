# platform/mcu/selftest: the closed-loop self-test (docs/mcu.md): the firmware's inner-loop and
# estimator steps against the simulated world's plant, motion and sensor models
# (platform/sim/plant, platform/sim/models, linked as targets on both builds), a summary
# without printf.
# Host: gimbal-selftest. Cortex-M7: gimbal-selftest.elf (+ .map, .bin, size figures).
add_library(gimbal_selftest STATIC
  src/selftest.cpp
  src/summary_format.cpp
)
add_library(gimbal::selftest ALIAS gimbal_selftest)
target_include_directories(gimbal_selftest PUBLIC include)
target_link_libraries(gimbal_selftest
  PUBLIC gimbal::fw_estimation gimbal::fw_inner_loop gimbal::control gimbal::estimator gimbal::sim_models
         gimbal::plant
  PRIVATE gimbal::core_flags)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_executable(gimbal-selftest src/main_mcu.cpp)
  set_target_properties(gimbal-selftest PROPERTIES SUFFIX ".elf")
  target_link_libraries(gimbal-selftest PRIVATE gimbal::selftest gimbal::mcu_board gimbal::core_flags)
  target_link_options(gimbal-selftest PRIVATE
    -Wl,-Map=$<TARGET_FILE_DIR:gimbal-selftest>/gimbal-selftest.map -Wl,--cref)
  add_custom_command(TARGET gimbal-selftest POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:gimbal-selftest>
            $<TARGET_FILE_DIR:gimbal-selftest>/gimbal-selftest.bin
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:gimbal-selftest>
    VERBATIM)
else()
  add_executable(gimbal-selftest src/main_host.cpp)
  target_link_libraries(gimbal-selftest PRIVATE gimbal::selftest gimbal::core_flags)
  # The same run with instruction-count marks, for tools/insn-count (qemu user mode + plugin).
  add_executable(gimbal-selftest-insn src/main_insn.cpp)
  target_link_libraries(gimbal-selftest-insn PRIVATE gimbal::selftest gimbal::core_flags)
endif()
