# The persistent parameter store: two slots, each record with a format and schema version, a
# sequence number and CRCs, the newest whole one loaded (docs/firmware/store.md). Portable core.
add_library(gimbal_fw_store src/param_store.cpp src/crc32.cpp src/pending_write.cpp)
add_library(gimbal::fw_store ALIAS gimbal_fw_store)
target_include_directories(gimbal_fw_store PUBLIC include)
target_link_libraries(gimbal_fw_store PUBLIC gimbal::hal PRIVATE gimbal::core_flags gimbal::warnings)
