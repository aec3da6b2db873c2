# platform/sim/can: a simulated CAN bus (several hal::CanBus nodes on one wire) with fault
# injection for tests and lock-step simulations. Host only.
add_library(gimbal_sim_can src/sim_can_bus.cpp)
add_library(gimbal::sim_can ALIAS gimbal_sim_can)
target_include_directories(gimbal_sim_can PUBLIC include)
target_link_libraries(gimbal_sim_can PUBLIC gimbal::hal PRIVATE gimbal::driver_can gimbal::warnings)
