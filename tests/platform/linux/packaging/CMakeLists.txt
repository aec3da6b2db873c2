# The gimbal-fw package (cmake/packaging.cmake): built with cpack and checked with dpkg-deb
# (files, conffiles, architecture, the units' key lines), the units checked with
# systemd-analyze verify where it exists; tools/flash's dry run and architecture refusal.
# Not in the sanitizer build: the package is the release binary's (an ASan one would need
# libasan in Depends); tools/flash's test is the same in every build.
add_test(NAME gimbal_fw_flash
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flash_test.sh ${PROJECT_SOURCE_DIR}/tools/flash)
set_tests_properties(gimbal_fw_flash PROPERTIES TIMEOUT 120)
if(NOT TARGET gimbal-fw OR NOT GIMBAL_DEB_ARCH OR GIMBAL_SANITIZE)
  return()
endif()
set(_out ${CMAKE_CURRENT_BINARY_DIR}/package)
add_test(NAME gimbal_fw_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR}
                 ${GIMBAL_DEB_ARCH} ${PROJECT_VERSION} ${_out}
                 "$<TARGET_PROPERTY:gimbal-fw,CROSSCOMPILING_EMULATOR>"
         COMMAND_EXPAND_LISTS)
set_tests_properties(gimbal_fw_package PROPERTIES TIMEOUT 300 FIXTURES_SETUP gimbal_fw_deb)
add_test(NAME gimbal_fw_package_units_verify
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/units_verify_test.sh ${_out})
set_tests_properties(gimbal_fw_package_units_verify PROPERTIES
  TIMEOUT 120 FIXTURES_REQUIRED gimbal_fw_deb SKIP_RETURN_CODE 77)
