# fuzz/firmware: the firmware's CAN receive path (firmware/app on the platform/sim devices),
# linked with the firmware and the simulated devices only (no plant, no lock-step runner).
gimbal_add_fuzzer(firmware_can_fuzz SOURCES firmware_can_fuzz.cpp MIN_CLANG 16
  LIBRARIES gimbal_fw_app gimbal_sim_dtg gimbal_sim_encoder gimbal_sim_can gimbal_sim_clock
            gimbal_sim_torque gimbal_sim_tick)
