# Unit tests of the heat_plate plugin's model (closed forms, Robin wavenumbers, the discrete view).
pdeode_add_test(NAME heat_plate_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/heat_plate_test.cpp
          $<TARGET_OBJECTS:heat_plate_model>)
