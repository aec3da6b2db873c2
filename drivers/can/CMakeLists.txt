# drivers/can: the CAN message set (gimbal.dbc, docs/protocols/can.md), its codec with AUTOSAR
# E2E profile-11 protection, and the checking receiver. Board code: no exceptions, no RTTI, no
# heap, no OS headers, no clock reads.
add_library(gimbal_driver_can
  src/crc8.cpp
  src/signal.cpp
  src/receiver.cpp
  src/ins_sample.cpp
)
add_library(gimbal::driver_can ALIAS gimbal_driver_can)
target_include_directories(gimbal_driver_can PUBLIC include)
target_link_libraries(gimbal_driver_can PUBLIC gimbal::hal gimbal::estimator PRIVATE gimbal::core_flags)
set(GIMBAL_CAN_DBC ${CMAKE_CURRENT_SOURCE_DIR}/gimbal.dbc CACHE INTERNAL "the gimbal's DBC file")
