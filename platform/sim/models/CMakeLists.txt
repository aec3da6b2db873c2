# The simulated world's portable models: vehicle motion (analytic presets and recorded
# tracks), the sensor models (DTG, INS, encoders) and their seeded random numbers. They build
# for the host and the Cortex-M7 (the self-test links them) and allocate only at construction.
add_library(gimbal_sim_models
  src/motion.cpp
  src/motion_presets.cpp
  src/motion_track.cpp
  src/sensors/dtg_model.cpp
  src/sensors/encoder_model.cpp
  src/sensors/ins_model.cpp
)
add_library(gimbal::sim_models ALIAS gimbal_sim_models)
target_include_directories(gimbal_sim_models PUBLIC include)
target_link_libraries(gimbal_sim_models PUBLIC gimbal::plant gimbal::control gimbal::estimator
  Eigen3::Eigen PRIVATE gimbal::core_flags)
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  # GCC 12 at -O3 with newlib's libstdc++ reports a false -Wrestrict inside std::string's
  # operator+ (GCC PR 105329, fixed in GCC 13) in MotionTrack::build's error messages, which
  # the image never calls. Only for this file; every other warning stays an error.
  set_source_files_properties(src/motion_track.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
# Two unity units, not one: the world's hot path (motion, the recorded track, the sensor models)
# is one, so that the compiler still inlines across it (with one object per source the world
# ran about half as fast under qemu-aarch64, and gimbal_fw_run_end's stop latency went over
# its 100 ms); the motion presets' tables are the other, the only object the config's
# validation needs, so that gimbal-fw (the board) takes no sensor model (see
# platform/sim/scenario).
set_target_properties(gimbal_sim_models PROPERTIES UNITY_BUILD_MODE GROUP)
set_source_files_properties(src/motion.cpp src/motion_track.cpp src/sensors/dtg_model.cpp
  src/sensors/encoder_model.cpp src/sensors/ins_model.cpp PROPERTIES UNITY_GROUP world)
