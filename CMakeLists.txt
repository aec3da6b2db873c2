cmake_minimum_required(VERSION 3.25)
project(gimbal_stabilization VERSION 0.1.0 LANGUAGES CXX)

# The portable core (estimator/, control/) builds without exceptions and RTTI, as the board
# and bare-metal builds will; tools/ and tests/ are host-only and may use the standard library
# freely.
set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GIMBAL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GIMBAL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GIMBAL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GIMBAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
include(cmake/subdirectories.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(estimator)
add_subdirectory(control)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(firmware)
# Bare metal (toolchain/arm-none-eabi-cortex-m7.cmake sets CMAKE_SYSTEM_NAME Generic): the
# portable core above, the simulated world's portable models (the self-test's plant, motion
# and sensors) and platform/mcu only. tools/, tests/, benchmarks/, platform/linux and the rest
# of platform/sim need an OS and are not configured.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_subdirectory(platform/sim/plant)
  add_subdirectory(platform/sim/models)
  add_subdirectory(platform/mcu)
  return()
endif()
add_subdirectory(platform)
add_subdirectory(tools)
include(cmake/packaging.cmake)  # the gimbal-fw .deb (cpack -G DEB; docs/board.md)

if(GIMBAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GIMBAL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# libFuzzer targets: clang only (cmake -DCMAKE_CXX_COMPILER=clang++ -DGIMBAL_BUILD_FUZZERS=ON).
option(GIMBAL_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(GIMBAL_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
