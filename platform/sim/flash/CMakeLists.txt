# platform/sim/flash: two emulated flash sectors as the parameter store's slots (hal::NvSlots),
# with a power cut at any byte for the store's tests (docs/firmware/store.md). Portable.
add_library(gimbal_sim_flash src/flash_slots.cpp)
add_library(gimbal::sim_flash ALIAS gimbal_sim_flash)
target_include_directories(gimbal_sim_flash PUBLIC include)
target_link_libraries(gimbal_sim_flash PUBLIC gimbal::hal PRIVATE gimbal::core_flags gimbal::warnings)
