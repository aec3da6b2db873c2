# hal/: interfaces only (header-only), the contract every platform implements.
add_library(gimbal_hal INTERFACE)
add_library(gimbal::hal ALIAS gimbal_hal)
target_include_directories(gimbal_hal INTERFACE include)
