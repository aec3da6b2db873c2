add_subdirectory(plant)
add_subdirectory(scenario)
add_subdirectory(closed_loop)
add_subdirectory(gimbal-sim)
