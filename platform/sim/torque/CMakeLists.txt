# platform/sim/torque: the simulated motor amplifiers (hal::TorqueOutput) whose last accepted
# command the simulation feeds to the plant. Host only.
add_library(gimbal_sim_torque src/sim_torque_output.cpp)
add_library(gimbal::sim_torque ALIAS gimbal_sim_torque)
target_include_directories(gimbal_sim_torque PUBLIC include)
target_link_libraries(gimbal_sim_torque PUBLIC gimbal::hal PRIVATE gimbal::warnings)
