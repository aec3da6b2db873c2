# fuzz/dtg: the DTG frame functions (the whole driver: fuzz/dtg_driver). They need neither the hal
# nor <expected>, so their source is compiled in directly and clang 14 builds them.
gimbal_add_fuzzer(dtg_frame_fuzz
  SOURCES dtg_frame_fuzz.cpp ${PROJECT_SOURCE_DIR}/drivers/dtg/src/dtg_frame.cpp
  INCLUDES ${PROJECT_SOURCE_DIR}/drivers/dtg/include ${PROJECT_SOURCE_DIR}/estimator/include)
