pdeode_add_test(NAME core_test SOURCES expression_test.cpp parameters_test.cpp)
