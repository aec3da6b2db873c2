# hal::NvSlots as two files written atomically (docs/firmware/store.md).
add_library(gimbal_platform_store src/file_slots.cpp)
add_library(gimbal::platform_store ALIAS gimbal_platform_store)
target_include_directories(gimbal_platform_store PUBLIC include)
target_link_libraries(gimbal_platform_store PUBLIC gimbal::hal PRIVATE gimbal::warnings)
