# hal::TorqueOutput over the kernel PWM sysfs interface (docs/platform/linux.md).
add_library(gimbal_platform_pwm src/pwm_torque_output.cpp)
add_library(gimbal::platform_pwm ALIAS gimbal_platform_pwm)
target_include_directories(gimbal_platform_pwm PUBLIC include)
target_link_libraries(gimbal_platform_pwm PUBLIC gimbal::hal PRIVATE gimbal::warnings)
