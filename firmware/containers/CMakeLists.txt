# The firmware's fixed-capacity containers (header-only, no heap): FixedRing.
add_library(gimbal_fw_containers INTERFACE)
add_library(gimbal::fw_containers ALIAS gimbal_fw_containers)
target_include_directories(gimbal_fw_containers INTERFACE include)
