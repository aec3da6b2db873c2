# drivers/dtg: the two-axis DTG's SPI front end (docs/protocols/dtg-spi.md, docs/drivers/dtg.md).
# Board code: no exceptions, no RTTI, no heap, no OS headers, no clock reads.
add_library(gimbal_driver_dtg
  src/dtg_frame.cpp
  src/dtg_driver.cpp
)
add_library(gimbal::driver_dtg ALIAS gimbal_driver_dtg)
target_include_directories(gimbal_driver_dtg PUBLIC include)
target_link_libraries(gimbal_driver_dtg PUBLIC gimbal::hal gimbal::estimator PRIVATE gimbal::core_flags)
