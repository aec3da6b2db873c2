# Simulated encoder disks: a hal::GpioEdgeSource at event level, fed by the joint trajectory.
add_library(gimbal_sim_encoder src/sim_encoder_source.cpp)
add_library(gimbal::sim_encoder ALIAS gimbal_sim_encoder)
target_include_directories(gimbal_sim_encoder PUBLIC include)
target_link_libraries(gimbal_sim_encoder PUBLIC gimbal::hal PRIVATE gimbal::estimator gimbal::warnings)
