# fuzz/config: the TOML config loader (tools/scenario). It uses std::expected, which libstdc++
# 12 offers to clang only from clang 16 on (with __cpp_concepts raised, see tools/run-fuzzers).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS 16)
  message(STATUS "fuzz/config: needs clang++ 16 or later, skipped")
  return()
endif()
add_executable(config_parse_fuzz config_parse_fuzz.cpp)
target_compile_options(config_parse_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
target_link_options(config_parse_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(config_parse_fuzz PRIVATE gimbal_scenario gimbal_warnings)
