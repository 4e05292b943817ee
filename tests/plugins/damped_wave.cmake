# Unit tests of the damped_wave plugin's model (closed forms, eigenvalues, discretization orders,
# grid-mode damping, the discrete Sylvester solution of Example 5.2, bad input).
pdeode_add_test(NAME damped_wave_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/damped_wave_test.cpp
          $<TARGET_OBJECTS:damped_wave_model>)
