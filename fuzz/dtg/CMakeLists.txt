# fuzz/dtg: libFuzzer target for the DTG frame functions (clang only; -DGIMBAL_BUILD_FUZZERS=ON).
# The driver itself is not fuzzed here: it includes hal/status.hpp, whose std::expected does not
# compile with clang 14 and libstdc++ 12 (<expected> needs __cpp_concepts >= 202002L). The frame
# functions need neither the hal nor <expected>, so their source is compiled in directly.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "fuzz/dtg: needs clang++, skipped")
  return()
endif()
add_executable(dtg_frame_fuzz dtg_frame_fuzz.cpp ${PROJECT_SOURCE_DIR}/drivers/dtg/src/dtg_frame.cpp)
target_include_directories(dtg_frame_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/drivers/dtg/include)
target_compile_options(dtg_frame_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=all)
target_link_options(dtg_frame_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(dtg_frame_fuzz PRIVATE gimbal_warnings)
