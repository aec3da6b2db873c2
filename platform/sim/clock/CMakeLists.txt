# platform/sim/clock: the simulation's monotonic clock (hal::MonotonicClock), advanced only by
# the simulation loop. Host only.
add_library(gimbal_sim_clock src/sim_clock.cpp)
target_include_directories(gimbal_sim_clock PUBLIC include)
target_link_libraries(gimbal_sim_clock PUBLIC gimbal_hal PRIVATE gimbal_warnings)
