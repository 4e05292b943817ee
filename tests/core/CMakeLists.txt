pdeode_add_test(NAME core_test SOURCES expression_test.cpp parameters_test.cpp)

# The run files' row streams: chunks compressed off the caller's thread, read back through HDF5.
pdeode_add_test(NAME row_appender_test SOURCES row_appender_test.cpp LIBS hdf5::hdf5)
