# platform/sim/ins: the host vehicle's INS as a CAN node: sim::InsModel samples sent as the
# DBC's four INS frames (drivers/can encoder side) on a hal::CanBus. Host only.
add_library(gimbal_sim_ins src/sim_ins_node.cpp)
add_library(gimbal::sim_ins ALIAS gimbal_sim_ins)
target_include_directories(gimbal_sim_ins PUBLIC include)
target_link_libraries(gimbal_sim_ins PUBLIC gimbal::hal gimbal::driver_can gimbal::scenario
  PRIVATE gimbal::warnings)
