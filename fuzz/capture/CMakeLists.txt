# fuzz/capture: libFuzzer target for the capture reader (tools/capture; clang only;
# -DGIMBAL_BUILD_FUZZERS=ON). frame.cpp and reader.cpp include neither the hal nor
# <expected>, so they are compiled in directly, with the sanitizers. Seed corpus: corpus/
# (tools/run-fuzzers passes it when it exists).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "fuzz/capture: needs clang++, skipped")
  return()
endif()
add_executable(capture_reader_fuzz capture_reader_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/tools/capture/src/frame.cpp
  ${PROJECT_SOURCE_DIR}/tools/capture/src/reader.cpp)
target_include_directories(capture_reader_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/tools/capture/include)
target_compile_options(capture_reader_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=all)
target_link_options(capture_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(capture_reader_fuzz PRIVATE gimbal_warnings)
