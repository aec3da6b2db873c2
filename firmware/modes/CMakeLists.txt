# firmware/modes: the operating-mode state machine (docs/firmware/modes.md). Portable core.
add_library(gimbal_fw_modes
  src/mode_machine.cpp
)
add_library(gimbal::fw_modes ALIAS gimbal_fw_modes)
target_include_directories(gimbal_fw_modes PUBLIC include)
target_link_libraries(gimbal_fw_modes PUBLIC gimbal::driver_can PRIVATE gimbal::core_flags gimbal::warnings)
