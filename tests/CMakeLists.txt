if(CMAKE_CROSSCOMPILING)
  # Cross builds (toolchain/*-linux-*.cmake): Debian has no GTest package for the target, so
  # Debian's googletest sources are built with the target's compiler, their headers as system
  # ones (not compiled with the project's warnings), gtest only (no gmock), nothing installed.
  # googletest 1.12 defines the GTest::gtest and GTest::gtest_main aliases itself.
  set(GIMBAL_GTEST_SOURCE_DIR /usr/src/googletest CACHE PATH "googletest sources (cross builds)")
  set(BUILD_GMOCK OFF CACHE BOOL "")
  set(INSTALL_GTEST OFF CACHE BOOL "")
  add_subdirectory(${GIMBAL_GTEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)
  # GCC 12 false positive in libstdc++'s string concatenation inlined into gtest.cc (GCC PR 105329).
  target_compile_options(gtest PRIVATE -Wno-restrict)
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

# gimbal_add_test(<name> SOURCES <files...> LIBS <targets...>)
function(gimbal_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main gimbal::warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# gimbal_count_allocations(<target>): the allocation counter of tests/support/alloc_counter.hpp.
function(gimbal_count_allocations target)
  target_sources(${target} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support/alloc_counter.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_link_options(${target} PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc)
endfunction()

add_subdirectory(estimator)
add_subdirectory(control)
add_subdirectory(plant)
add_subdirectory(scenario)
add_subdirectory(closed_loop)
add_subdirectory(gimbal_sim)
add_subdirectory(lockstep)
add_subdirectory(fw_config)
add_subdirectory(core_no_heap)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(firmware)
add_subdirectory(platform)
add_subdirectory(replay)
add_subdirectory(capture)
add_subdirectory(insn_count)
add_subdirectory(soak)
add_subdirectory(layers)
