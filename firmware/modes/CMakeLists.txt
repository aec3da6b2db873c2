# firmware/modes: the operating-mode state machine (docs/firmware/modes.md). Portable core.
add_library(gimbal_fw_modes
  src/mode_machine.cpp
)
target_include_directories(gimbal_fw_modes PUBLIC include)
target_link_libraries(gimbal_fw_modes PUBLIC gimbal_driver_can PRIVATE gimbal_core_flags gimbal_warnings)
