# platform/sim/clock: the simulation's monotonic clock (hal::MonotonicClock), advanced only by
# the simulation loop. Host only.
add_library(gimbal_sim_clock src/sim_clock.cpp)
add_library(gimbal::sim_clock ALIAS gimbal_sim_clock)
target_include_directories(gimbal_sim_clock PUBLIC include)
target_link_libraries(gimbal_sim_clock PUBLIC gimbal::hal PRIVATE gimbal::warnings)
