# The firmware's parameters (docs/firmware/parameters.md): the gimbal's config schema, which the
# host's TOML reader, writer and range check visit too (gimbal_schema.hpp, header-only), and
# the parameter table, one more visitor of it (param_table.hpp), and the cross-key rules
# (gimbal_rules.hpp). Portable core.
add_library(gimbal_fw_params src/param_table.cpp src/gimbal_rules.cpp src/param_blob.cpp)
add_library(gimbal::fw_params ALIAS gimbal_fw_params)
target_include_directories(gimbal_fw_params PUBLIC include)
target_link_libraries(gimbal_fw_params PUBLIC gimbal::control gimbal::estimator gimbal::hal
  gimbal::fw_estimation gimbal::firmware_config PRIVATE gimbal::core_flags gimbal::warnings)
