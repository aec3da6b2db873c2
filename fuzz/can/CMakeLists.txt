# fuzz/can: libFuzzer target for the CAN codec and receivers (clang only;
# -DGIMBAL_BUILD_FUZZERS=ON). The codec, CRC and receiver sources include neither the hal nor
# <expected> (which clang 14 cannot compile with libstdc++ 12), so they are compiled in here
# with the sanitizers; only can_port.hpp (not fuzzed) touches hal::CanBus.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "fuzz/can: needs clang++, skipped")
  return()
endif()
add_executable(can_codec_fuzz can_codec_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/drivers/can/src/crc8.cpp
  ${PROJECT_SOURCE_DIR}/drivers/can/src/signal.cpp
  ${PROJECT_SOURCE_DIR}/drivers/can/src/receiver.cpp
  ${PROJECT_SOURCE_DIR}/drivers/can/src/ins_sample.cpp)
target_include_directories(can_codec_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/drivers/can/include)
target_compile_options(can_codec_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=all -fno-exceptions -fno-rtti)
target_link_options(can_codec_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(can_codec_fuzz PRIVATE gimbal_warnings)
