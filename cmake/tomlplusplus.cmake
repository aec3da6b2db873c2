include_guard(GLOBAL)
# toml++ through pkg-config, as one GLOBAL imported target (PkgConfig::TOMLPLUSPLUS) for every
# folder that reads TOML (platform/sim/scenario, tools/fw_config). pkg-config does not mark include
# directories as system ones: done here, so that toml++'s headers are not compiled with the
# project's warnings-as-errors.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET GLOBAL tomlplusplus)
get_target_property(_toml_includes PkgConfig::TOMLPLUSPLUS INTERFACE_INCLUDE_DIRECTORIES)
if(_toml_includes)
  set_target_properties(PkgConfig::TOMLPLUSPLUS PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_toml_includes}")
endif()
