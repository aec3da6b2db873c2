# libgpiod 1.6 (the v1 character-device uAPI) adapter for hal::GpioEdgeSource. All libgpiod
# use stays in this folder; a libgpiod 2 adapter will sit beside it. Skipped, not failed,
# when libgpiod-dev is missing.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GPIOD QUIET IMPORTED_TARGET libgpiod<2)
endif()
if(NOT GPIOD_FOUND)
  message(STATUS "libgpiod 1.x not found (apt-get install libgpiod-dev): gimbal_platform_gpiod skipped")
  return()
endif()
add_library(gimbal_platform_gpiod src/gpiod_edge_source.cpp)
add_library(gimbal::platform_gpiod ALIAS gimbal_platform_gpiod)
target_include_directories(gimbal_platform_gpiod PUBLIC include)
target_link_libraries(gimbal_platform_gpiod PUBLIC gimbal::hal PRIVATE PkgConfig::GPIOD gimbal::platform_clock gimbal::core_flags)
