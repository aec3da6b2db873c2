# fuzz/capture: the capture reader (tools/capture). frame.cpp and reader.cpp include neither the
# hal nor <expected>, so they are compiled in directly. Seed corpus: corpus/.
gimbal_add_fuzzer(capture_reader_fuzz
  SOURCES capture_reader_fuzz.cpp ${PROJECT_SOURCE_DIR}/tools/capture/src/frame.cpp
          ${PROJECT_SOURCE_DIR}/tools/capture/src/reader.cpp
  INCLUDES ${PROJECT_SOURCE_DIR}/tools/capture/include)
