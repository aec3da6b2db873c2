# The scenario's TOML config (host only): SimConfig, its reader, validation and writer, the
# fault schedule, and the set-up of the models from a config. The models are sim_models; the
# TOML reader and the gimbal's own sections are platform/config's.
include(${PROJECT_SOURCE_DIR}/cmake/tomlplusplus.cmake)

add_library(gimbal_scenario
  src/config.cpp
  src/config_load.cpp
  src/config_validate.cpp
  src/config_write.cpp
  src/fault_schedule.cpp
  src/fault_schedule_toml.cpp
  src/setup.cpp
)
add_library(gimbal::scenario ALIAS gimbal_scenario)
target_include_directories(gimbal_scenario PUBLIC include)
target_link_libraries(gimbal_scenario PUBLIC gimbal::config gimbal::sim_models gimbal::plant gimbal::control
  gimbal::estimator Eigen3::Eigen PRIVATE gimbal::warnings PkgConfig::TOMLPLUSPLUS)
