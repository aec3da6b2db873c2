# A tuning run on one axis: the excitation TUNE adds to its torque and the hard limits that
# abort it (docs/tuning.md). Portable core.
add_library(gimbal_fw_tune
  src/tuning_run.cpp
)
add_library(gimbal::fw_tune ALIAS gimbal_fw_tune)
target_include_directories(gimbal_fw_tune PUBLIC include)
target_link_libraries(gimbal_fw_tune PUBLIC gimbal::control PRIVATE gimbal::core_flags gimbal::warnings)
