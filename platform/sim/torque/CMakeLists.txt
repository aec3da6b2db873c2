# platform/sim/torque: the simulated motor amplifiers (hal::TorqueOutput) whose last accepted
# command the simulation feeds to the plant. Host only.
add_library(gimbal_sim_torque src/sim_torque_output.cpp)
target_include_directories(gimbal_sim_torque PUBLIC include)
target_link_libraries(gimbal_sim_torque PUBLIC gimbal_hal PRIVATE gimbal_warnings)
