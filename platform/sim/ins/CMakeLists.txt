# platform/sim/ins: the host vehicle's INS as a CAN node: sim::InsModel samples sent as the
# DBC's four INS frames (drivers/can encoder side) on a hal::CanBus. Host only.
add_library(gimbal_sim_ins src/sim_ins_node.cpp)
target_include_directories(gimbal_sim_ins PUBLIC include)
target_link_libraries(gimbal_sim_ins PUBLIC gimbal_hal gimbal_driver_can gimbal_scenario
  PRIVATE gimbal_warnings)
