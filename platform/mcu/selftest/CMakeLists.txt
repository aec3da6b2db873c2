# platform/mcu/selftest: the closed-loop self-test (docs/mcu.md): the portable core's
# FusionEstimator and Stabilizer against the host simulator's plant, motion and sensor models
# (tools/plant, tools/scenario), a summary without printf. The MCU build compiles those model
# sources unchanged (the list must follow the motion and sensor files of
# tools/scenario/CMakeLists.txt); the host links the libraries built from them.
# Host: gimbal-selftest. Cortex-M7: gimbal-selftest.elf (+ .map, .bin, size figures).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(_tools ${PROJECT_SOURCE_DIR}/tools)
  add_library(gimbal_selftest_models STATIC
    ${_tools}/plant/src/gimbal_dynamics.cpp
    ${_tools}/scenario/src/motion.cpp
    ${_tools}/scenario/src/motion_presets.cpp
    ${_tools}/scenario/src/motion_track.cpp
    ${_tools}/scenario/src/sensors/dtg_model.cpp
    ${_tools}/scenario/src/sensors/ins_model.cpp
    ${_tools}/scenario/src/sensors/encoder_model.cpp
  )
  # GCC 12 at -O3 with newlib's libstdc++ reports a false -Wrestrict inside std::string's
  # operator+ (GCC PR 105329, fixed in GCC 13) in MotionTrack::build's error messages, which
  # the image never calls. Only for this file; every other warning stays an error.
  set_source_files_properties(${_tools}/scenario/src/motion_track.cpp PROPERTIES
    COMPILE_OPTIONS "-Wno-restrict")
  add_library(gimbal::selftest_models ALIAS gimbal_selftest_models)
  target_include_directories(gimbal_selftest_models PUBLIC ${_tools}/plant/include
                                                            ${_tools}/scenario/include)
  target_link_libraries(gimbal_selftest_models PUBLIC gimbal::control gimbal::estimator
                        Eigen3::Eigen PRIVATE gimbal::core_flags)
else()
  # The host builds the same sources as tools/plant and tools/scenario already.
  add_library(gimbal_selftest_models INTERFACE)
  add_library(gimbal::selftest_models ALIAS gimbal_selftest_models)
  target_link_libraries(gimbal_selftest_models INTERFACE gimbal::plant gimbal::scenario)
endif()

add_library(gimbal_selftest STATIC
  src/selftest.cpp
  src/summary_format.cpp
)
add_library(gimbal::selftest ALIAS gimbal_selftest)
target_include_directories(gimbal_selftest PUBLIC include)
target_link_libraries(gimbal_selftest
  PUBLIC gimbal::fw_estimation gimbal::fw_inner_loop gimbal::control gimbal::estimator gimbal::selftest_models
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
