# platform/sim/lockstep: the firmware (firmware/app) on a simulated board (plant, byte-level devices,
# INS on a simulated CAN wire), in lock-step or in real time. Host-only.
find_package(fmt REQUIRED)
add_library(gimbal_lockstep
  src/sim_board.cpp
  src/firmware_loop.cpp
  src/fault_injector.cpp
  src/real_time_world_waiter.cpp
)
add_library(gimbal::lockstep ALIAS gimbal_lockstep)
target_include_directories(gimbal_lockstep PUBLIC include)
target_link_libraries(gimbal_lockstep
  PUBLIC gimbal::fw_app gimbal::fw_recording gimbal::closed_loop gimbal::scenario gimbal::plant gimbal::sim_dtg
         gimbal::sim_encoder gimbal::sim_can gimbal::sim_ins gimbal::sim_clock gimbal::sim_torque
         gimbal::sim_tick fmt::fmt
  PRIVATE gimbal::warnings)
