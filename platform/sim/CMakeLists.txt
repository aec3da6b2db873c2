# Each subfolder is added once it holds a CMakeLists.txt (one per driver, platform or target).
gimbal_add_subdirectories()
