# Each subfolder is added once it holds a CMakeLists.txt (one per firmware part).
gimbal_add_subdirectories()
