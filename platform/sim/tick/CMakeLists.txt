# platform/sim/tick: the lock-step hal::TickWaiter (advances the simulated world and the
# SimClock to each tick's deadline). Host only.
add_library(gimbal_sim_tick src/sim_tick_waiter.cpp)
add_library(gimbal::sim_tick ALIAS gimbal_sim_tick)
target_include_directories(gimbal_sim_tick PUBLIC include)
target_link_libraries(gimbal_sim_tick PUBLIC gimbal::hal gimbal::sim_clock PRIVATE gimbal::warnings)
