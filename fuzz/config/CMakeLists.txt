# fuzz/config: the TOML config loader (platform/sim/scenario). It uses std::expected, which libstdc++
# 12 offers to clang only from clang 16 on (with __cpp_concepts raised, see tools/run-fuzzers).
gimbal_add_fuzzer(config_parse_fuzz SOURCES config_parse_fuzz.cpp LIBRARIES gimbal_scenario
  MIN_CLANG 16)
