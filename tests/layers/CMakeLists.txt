# The layers (docs/architecture.md): no include in the source tree points up them, and the
# checker reports one that does (its self-test on a made-up tree).
add_test(NAME include_layers
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check-include-layers ${PROJECT_SOURCE_DIR})
add_test(NAME include_layers_self_test
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check-include-layers --self-test)
