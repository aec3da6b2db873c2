# Host-only tools; each subfolder with a CMakeLists.txt is added (plant, scenario, closed_loop,
# lockstep, gimbal-sim, ...).
gimbal_add_subdirectories()
