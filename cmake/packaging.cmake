# The gimbal-fw Debian package (docs/board.md): `cpack -G DEB` in a build tree, or `cmake
# --build <dir> --target package`. It holds
#   /usr/bin/gimbal-fw                            the firmware
#   /etc/gimbal/gimbal-fw.toml                    the reference board's config (conffile)
#   /etc/default/gimbal-can                       CAN bit rate, restart-ms, txqueuelen (conffile)
#   /lib/systemd/system/gimbal-fw.service         Type=notify, watchdog, real-time limits
#   /lib/systemd/system/gimbal-can@.service       the CAN interface's set-up (oneshot, ip link)
#   /usr/share/doc/gimbal-fw/board.md             the board, the procedure, the pin map
# The package's architecture is the build's target (CMAKE_SYSTEM_PROCESSOR, which the aarch64
# toolchain file sets): arm64 from the cross build, amd64 from a host build. Included last
# from the top-level CMakeLists.txt.
if(NOT TARGET gimbal-fw)
  message(STATUS "packaging: no gimbal-fw target (libgpiod-dev missing?): no package")
  return()
endif()

# Debian architecture of the target: from the multiarch triplet the compiler reports
# (CMAKE_LIBRARY_ARCHITECTURE: aarch64-linux-gnu, arm-linux-gnueabihf, x86_64-linux-gnu), else
# from CMAKE_SYSTEM_PROCESSOR, which the toolchain files set; GIMBAL_DEB_ARCH overrides both.
string(TOLOWER "${CMAKE_SYSTEM_PROCESSOR}" _gimbal_cpu)
set(_gimbal_triplet "${CMAKE_LIBRARY_ARCHITECTURE}")
if(_gimbal_triplet MATCHES "^aarch64-" OR _gimbal_cpu MATCHES "^(aarch64|arm64|armv8.*)$")
  set(_gimbal_deb_arch arm64)
elseif(_gimbal_triplet MATCHES "^x86_64-" OR _gimbal_cpu MATCHES "^(x86_64|amd64)$")
  set(_gimbal_deb_arch amd64)
elseif(_gimbal_triplet MATCHES "^arm-linux-gnueabihf$" OR _gimbal_cpu MATCHES "^(arm|armv7.*|armhf)$")
  set(_gimbal_deb_arch armhf)
elseif(_gimbal_triplet MATCHES "^i386-" OR _gimbal_cpu MATCHES "^(i.86|x86)$")
  set(_gimbal_deb_arch i386)
elseif(_gimbal_cpu MATCHES "^riscv64$")
  set(_gimbal_deb_arch riscv64)
else()
  set(_gimbal_deb_arch "")
endif()
set(GIMBAL_DEB_ARCH "${_gimbal_deb_arch}" CACHE STRING
    "Debian architecture of the package (default: from the target's triplet or processor)")
if(GIMBAL_DEB_ARCH STREQUAL "")
  message(STATUS "packaging: no Debian architecture for '${CMAKE_LIBRARY_ARCHITECTURE}' / "
                 "'${CMAKE_SYSTEM_PROCESSOR}' (set GIMBAL_DEB_ARCH): no package")
  return()
endif()

# cpack (and `make install`) must not build the whole tree first (every test and benchmark:
# minutes on this 2-core machine, and not what a board package needs): build gimbal-fw, then
# run cpack. A missing gimbal-fw then fails the install step, naming the file.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(_gimbal_pkg ${PROJECT_SOURCE_DIR}/packaging)
install(TARGETS gimbal-fw RUNTIME DESTINATION bin COMPONENT gimbal-fw)
install(FILES ${_gimbal_pkg}/etc/gimbal/gimbal-fw.toml DESTINATION /etc/gimbal
        PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ COMPONENT gimbal-fw)
install(FILES ${_gimbal_pkg}/etc/default/gimbal-can DESTINATION /etc/default
        PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ COMPONENT gimbal-fw)
install(FILES ${_gimbal_pkg}/systemd/gimbal-fw.service ${_gimbal_pkg}/systemd/gimbal-can@.service
        DESTINATION /lib/systemd/system
        PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ COMPONENT gimbal-fw)
install(FILES ${PROJECT_SOURCE_DIR}/docs/board.md DESTINATION share/doc/gimbal-fw
        PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ COMPONENT gimbal-fw)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME gimbal-fw)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "Gimbal firmware team <gimbal-fw@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Gimbal stabilization firmware (gimbal-fw) and its service")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${GIMBAL_DEB_ARCH})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # gimbal-fw_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Written out, not dpkg-shlibdeps: that would need the target's libraries installed on the
# build machine for a cross build. The list is what dpkg-shlibdeps gives for the host build
# (Debian 12: gimbal-fw links libgpiod 1.6, fmt 9, toml++ 3, libstdc++, glibc), plus ip for
# the CAN set-up unit and systemd; the ctest gimbal_fw_package checks on a native build that
# every library package dpkg-shlibdeps names is in it.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.35), libfmt9 (>= 9.1.0), libgcc-s1 (>= 3.0), libgpiod2 (>= 1.5.1), "
    "libstdc++6 (>= 11), libtomlplusplus3 (>= 3.2.0), iproute2, systemd")
string(JOIN "" CPACK_DEBIAN_PACKAGE_DEPENDS ${CPACK_DEBIAN_PACKAGE_DEPENDS})
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${_gimbal_pkg}/debian/conffiles ${_gimbal_pkg}/debian/postinst ${_gimbal_pkg}/debian/prerm
    ${_gimbal_pkg}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
