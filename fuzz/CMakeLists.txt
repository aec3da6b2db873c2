# libFuzzer targets (docs/fuzzing.md), clang only: -DGIMBAL_BUILD_FUZZERS=ON, as tools/run-fuzzers
# configures them.

# gimbal_add_fuzzer(<name>_fuzz SOURCES ... [LIBRARIES ...] [INCLUDES ...] [MIN_CLANG <version>]
#                   [CORE_FLAGS]):
# one target, built with libFuzzer, ASan and UBSan (UB not recovered), the fuzz/support headers
# on its include path. MIN_CLANG: clang 16 for anything that includes the hal (its std::expected,
# see tools/run-fuzzers); CORE_FLAGS: -fno-exceptions -fno-rtti, as the portable core builds.
# Every library it links is built with the fuzz build's flags. tools/run-fuzzers finds the
# targets by this call (or an add_executable(<name>_fuzz ...) line) in fuzz/*/CMakeLists.txt.
function(gimbal_add_fuzzer name)
  cmake_parse_arguments(F "CORE_FLAGS" "MIN_CLANG" "SOURCES;LIBRARIES;INCLUDES" ${ARGN})
  if(NOT F_MIN_CLANG)
    set(F_MIN_CLANG 14)
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS F_MIN_CLANG)
    message(STATUS "${name}: needs clang++ ${F_MIN_CLANG} or later, skipped")
    return()
  endif()
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/fuzz/support ${F_INCLUDES})
  target_compile_options(${name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all)
  if(F_CORE_FLAGS)
    target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${F_LIBRARIES} gimbal::warnings)
endfunction()

# Each subfolder is added once it holds a CMakeLists.txt (one per target or group of targets).
gimbal_add_subdirectories()
