include(${PROJECT_SOURCE_DIR}/cmake/tomlplusplus.cmake)

add_library(gimbal_scenario
  src/config.cpp
  src/config_format.cpp
  src/config_load.cpp
  src/config_validate.cpp
  src/config_write.cpp
  src/fault_schedule.cpp
  src/fault_schedule_toml.cpp
  src/motion.cpp
  src/motion_presets.cpp
  src/motion_track.cpp
  src/setup.cpp
  src/sensors/dtg_model.cpp
  src/sensors/encoder_model.cpp
  src/sensors/ins_model.cpp
)
add_library(gimbal::scenario ALIAS gimbal_scenario)
target_include_directories(gimbal_scenario PUBLIC include)
target_link_libraries(gimbal_scenario PUBLIC gimbal::plant gimbal::control gimbal::estimator Eigen3::Eigen
  PRIVATE gimbal::warnings PkgConfig::TOMLPLUSPLUS)
