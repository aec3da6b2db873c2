# x4 quadrature decoder and the three-encoder driver (portable core: no exceptions, no RTTI,
# no heap, no OS headers, no clock reads).
add_library(gimbal_driver_encoder
  src/quadrature_channel.cpp
  src/encoder_driver.cpp
)
add_library(gimbal::driver_encoder ALIAS gimbal_driver_encoder)
target_include_directories(gimbal_driver_encoder PUBLIC include)
target_link_libraries(gimbal_driver_encoder PUBLIC gimbal::hal gimbal::estimator PRIVATE gimbal::core_flags)
