# fuzz/can: the CAN codec and receivers. The codec, CRC and receiver sources include neither the
# hal nor <expected> (which clang 14 cannot compile with libstdc++ 12), so they are compiled in
# here; only can_port.hpp (not fuzzed) touches hal::CanBus.
set(src ${PROJECT_SOURCE_DIR}/drivers/can/src)
gimbal_add_fuzzer(can_codec_fuzz CORE_FLAGS
  SOURCES can_codec_fuzz.cpp ${src}/crc8.cpp ${src}/signal.cpp ${src}/receiver.cpp
          ${src}/ins_sample.cpp
  INCLUDES ${PROJECT_SOURCE_DIR}/drivers/can/include ${PROJECT_SOURCE_DIR}/estimator/include)
