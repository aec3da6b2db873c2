# fuzz/dtg_driver: the whole DTG driver (DtgDriver through hal::SpiDevice), linked with the
# driver library alone.
gimbal_add_fuzzer(dtg_driver_fuzz SOURCES dtg_driver_fuzz.cpp LIBRARIES gimbal_driver_dtg
  MIN_CLANG 16 CORE_FLAGS)
