gimbal_add_test(hal_contract_tests SOURCES hal_contract_test.cpp LIBS gimbal::hal)
