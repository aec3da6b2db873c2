# hal/: interfaces only (header-only), the contract every platform implements.
add_library(gimbal_hal INTERFACE)
target_include_directories(gimbal_hal INTERFACE include)
