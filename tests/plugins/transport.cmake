# Unit tests of the transport plugin's model (closed forms, discretization orders, bad input).
pdeode_add_test(NAME transport_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/transport_test.cpp
          $<TARGET_OBJECTS:transport_model>)
