find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
# pkg-config does not mark include directories as system ones: do it here so that toml++'s
# headers are not compiled with the project's warnings-as-errors.
get_target_property(_toml_includes PkgConfig::TOMLPLUSPLUS INTERFACE_INCLUDE_DIRECTORIES)
if(_toml_includes)
  set_target_properties(PkgConfig::TOMLPLUSPLUS PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_toml_includes}")
endif()

add_library(gimbal_scenario
  src/config.cpp
  src/config_format.cpp
  src/config_load.cpp
  src/config_validate.cpp
  src/config_write.cpp
  src/motion.cpp
  src/motion_presets.cpp
  src/setup.cpp
  src/sensors/dtg_model.cpp
  src/sensors/encoder_model.cpp
  src/sensors/ins_model.cpp
)
target_include_directories(gimbal_scenario PUBLIC include)
target_link_libraries(gimbal_scenario PUBLIC gimbal_plant gimbal_control gimbal_estimator Eigen3::Eigen
  PRIVATE gimbal_warnings PkgConfig::TOMLPLUSPLUS)
