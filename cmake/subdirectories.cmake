# gimbal_add_subdirectories(): add every immediate subfolder that holds a CMakeLists.txt, in
# name order. The folders that grow one entry per driver, platform or fuzz target use it, so a
# new one is picked up without editing its parent.
function(gimbal_add_subdirectories)
  file(GLOB _subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _subdirs)
  foreach(sub IN LISTS _subdirs)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
      add_subdirectory(${sub})
    endif()
  endforeach()
endfunction()
