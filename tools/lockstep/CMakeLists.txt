# tools/lockstep: the firmware (firmware/app) on a simulated board (plant, byte-level devices,
# INS on a simulated CAN wire), in lock-step or in real time. Host-only.
find_package(fmt REQUIRED)
add_library(gimbal_lockstep
  src/sim_board.cpp
  src/firmware_loop.cpp
  src/fault_injector.cpp
  src/real_time_world_waiter.cpp
)
target_include_directories(gimbal_lockstep PUBLIC include)
target_link_libraries(gimbal_lockstep
  PUBLIC gimbal_fw_app gimbal_fw_recording gimbal_closed_loop gimbal_scenario gimbal_plant gimbal_sim_dtg
         gimbal_sim_encoder gimbal_sim_can gimbal_sim_ins gimbal_sim_clock gimbal_sim_torque
         gimbal_sim_tick fmt::fmt
  PRIVATE gimbal_warnings)
