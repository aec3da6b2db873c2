# Simulated encoder disks: a hal::GpioEdgeSource at event level, fed by the joint trajectory.
add_library(gimbal_sim_encoder src/sim_encoder_source.cpp)
target_include_directories(gimbal_sim_encoder PUBLIC include)
target_link_libraries(gimbal_sim_encoder PUBLIC gimbal_hal PRIVATE gimbal_warnings)
