# platform/linux/process: run a program with an argument vector through posix_spawnp (never a
# shell) and wait for it; how gimbal-sim and gimbal-replay start their plot scripts.
add_library(gimbal_platform_process src/run_program.cpp)
add_library(gimbal::platform_process ALIAS gimbal_platform_process)
target_include_directories(gimbal_platform_process PUBLIC include)
target_link_libraries(gimbal_platform_process PRIVATE gimbal::warnings)
