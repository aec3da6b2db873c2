# drivers/can: codec, E2E CRC, receiver; and the cross-check against the DBC with canmatrix.
gimbal_add_test(can_crc8_test SOURCES crc8_test.cpp LIBS gimbal::driver_can)
gimbal_add_test(can_codec_test SOURCES codec_test.cpp LIBS gimbal::driver_can)
gimbal_add_test(can_receiver_test SOURCES receiver_test.cpp LIBS gimbal::driver_can)
gimbal_add_test(can_ins_sample_test SOURCES ins_sample_test.cpp LIBS gimbal::driver_can)

# The C++ side of the DBC cross-check (not a gtest): encodes/decodes candump logs.
add_executable(can_dbc_vectors can_dbc_vectors.cpp)
target_link_libraries(can_dbc_vectors PRIVATE gimbal::driver_can gimbal::warnings)
# Needs Debian's python3-canmatrix and python3-can (tools/ensure-deps); fails saying so if
# they are missing. In a cross build the host's python runs can_dbc_vectors under the
# toolchain's emulator (qemu-user), passed as the script's trailing arguments (empty on the host).
add_test(NAME can_dbc_crosscheck
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dbc_crosscheck.py
          $<TARGET_FILE:can_dbc_vectors> ${PROJECT_SOURCE_DIR}/drivers/can/gimbal.dbc
          "$<TARGET_PROPERTY:can_dbc_vectors,CROSSCOMPILING_EMULATOR>"
  COMMAND_EXPAND_LISTS)
