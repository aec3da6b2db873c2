# The config file's reader (host and board Linux, toml++): the one TOML reader that gimbal-sim,
# gimbal-fw and gimbal-fw-sim read their sections with, the generic range validator and
# writer, and the gimbal's own sections (loop rates, plant, estimator, fusion, controller)
# that the board reads without the simulated world's.
include(${PROJECT_SOURCE_DIR}/cmake/tomlplusplus.cmake)
add_library(gimbal_config src/format.cpp src/toml_reader.cpp src/gimbal_config.cpp)
add_library(gimbal::config ALIAS gimbal_config)
target_include_directories(gimbal_config PUBLIC include)
target_link_libraries(gimbal_config PUBLIC gimbal::control gimbal::estimator gimbal::fw_params Eigen3::Eigen
  PkgConfig::TOMLPLUSPLUS PRIVATE gimbal::warnings)
